// Writes the seeds of tests/fuzz/corpus/fuzz_bridge/ (committed; rerun after a change of the
// record layout in fuzz_bridge.cpp or of ParamEvent): short conversations between Foxglove clients
// and a controller, in fuzz_bridge's records.
//   make_bridge_seeds OUTDIR
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "adaptarm/transport/cdr.hpp"
#include "adaptarm/transport/messages.hpp"
#include "output_dir.hpp"

namespace {

using namespace adaptarm;

enum : std::uint8_t { kText = 0, kEvent = 1, kClient1 = 2, kPastResend = 8, kPastTimeout = 16, kDisconnect3 = 32 };

struct Conversation {
  std::vector<std::uint8_t> bytes;
  Conversation& record(std::uint8_t kind, const std::vector<std::uint8_t>& payload) {
    bytes.push_back(kind);
    bytes.push_back(static_cast<std::uint8_t>(payload.size() & 0xff));
    bytes.push_back(static_cast<std::uint8_t>(payload.size() >> 8));
    bytes.insert(bytes.end(), payload.begin(), payload.end());
    return *this;
  }
  Conversation& text(const std::string& json, std::uint8_t flags = 0) {
    return record(kText | flags, {json.begin(), json.end()});
  }
  Conversation& event(const msg::ParamEvent& e, std::uint8_t flags = 0) {
    std::vector<std::uint8_t> cdr;
    if (!transport::cdr_encode(e, cdr)) throw std::runtime_error("cdr_encode(ParamEvent) failed");
    return record(kEvent | flags, cdr);
  }
};

// What the controller publishes: its whole set, and the request it answers (0: none).
msg::ParamEvent controller_event(std::uint64_t request_id, bool accepted, double k) {
  msg::ParamEvent e;
  e.request_id = request_id;
  e.target = "controller";
  e.name = request_id ? "K" : "";
  e.accepted = accepted;
  e.reason = accepted ? "" : "K = [-1 20]: must be positive";
  e.applied_at_seq = 42;
  e.parameters = {{"K", {k, 20}, "N*m*s/rad"}, {"freeze_adaptation", {0}, ""}};
  return e;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = adaptarm::test_support::output_dir_argument(argc, argv);
  const auto write = [&](const std::string& name, const Conversation& c) {
    std::ofstream(dir + "/" + name, std::ios::binary).write(reinterpret_cast<const char*>(c.bytes.data()),
                                                            static_cast<std::streamsize>(c.bytes.size()));
  };
  write("set_accepted", Conversation{}
                            .event(controller_event(0, true, 20))
                            .text(R"({"op":"getParameters","parameterNames":[],"id":"all"})")
                            .text(R"({"op":"setParameters","parameters":[{"name":"controller.K","value":[30,20]}],"id":"s1"})")
                            .event(controller_event(1, true, 30)));
  write("set_refused", Conversation{}
                           .event(controller_event(0, true, 20))
                           .text(R"({"op":"setParameters","parameters":[{"name":"controller.K","value":[-1,20]}],"id":"s2"})")
                           .event(controller_event(1, false, 20)));
  write("subscribe_updates", Conversation{}
                                 .text(R"({"op":"subscribeParameterUpdates","parameterNames":["controller.K"]})", kClient1)
                                 .event(controller_event(0, true, 20))
                                 .event(controller_event(0, true, 25))
                                 .text(R"({"op":"unsubscribeParameterUpdates","parameterNames":["controller.K"]})", kClient1));
  write("resend_then_timeout", Conversation{}
                                   .text(R"({"op":"setParameters","parameters":[{"name":"plant.friction","value":1.5},{"name":"controller.freeze_adaptation","value":true}]})")
                                   .text(R"({"op":"getParameters","parameterNames":["plant.friction"]})", kPastResend)
                                   .text(R"({"op":"getParameters","parameterNames":[]})", kPastTimeout));
  write("bad_client_texts", Conversation{}
                                .text(R"({"op":"setParameters","parameters":[{"name":"K","value":"fast"}]})")
                                .text(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":2}]})")
                                .text(R"({"op":"advertise"})")
                                .text("not json", 6 | kDisconnect3));
  return 0;
}
