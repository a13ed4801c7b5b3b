// libFuzzer target: the Foxglove bridge's two outside inputs, as one conversation. Clients send
// text over the WebSocket (parse_client_message); targets answer with param_event bytes over DDS
// (cdr_decode<ParamEvent>). Both drive one ParameterBridge, as the bridge node does.
// Input: records of [kind][length: 2 bytes, little-endian][payload]. Kind bit 0 picks the source
// (0: a client's text, 1: a param_event), bits 1-2 the client (0-3), bit 3 advances the clock past
// the bridge's re-send interval, bit 4 past its timeout, bit 5 disconnects client 3 afterwards.
// A bad client text must end in ProtocolError, bad event bytes in a refused decode; everything
// the bridge sends a client must be JSON a client can parse. A crash, a sanitizer report, any
// other exception or unparsable output is a finding.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <variant>

#include <nlohmann/json.hpp>

#include "adaptarm/bridge/parameter_bridge.hpp"
#include "adaptarm/bridge/protocol.hpp"
#include "adaptarm/transport/cdr.hpp"

namespace {

using namespace adaptarm;
using bridge::ClientId;

// What the bridge node does with each parsed message (bridge/src/bridge_node.cpp); topic
// subscriptions need DDS readers and are left out.
struct Dispatch {
  bridge::ParameterBridge& params;
  ClientId client;
  double now_s;
  bridge::ParameterOutput& out;
  void operator()(const bridge::GetParameters& m) const { params.on_get(client, m, out); }
  void operator()(const bridge::SetParameters& m) const { params.on_set(client, m, now_s, out); }
  void operator()(const bridge::SubscribeParameterUpdates& m) const { params.subscribe(client, m.names); }
  void operator()(const bridge::UnsubscribeParameterUpdates& m) const { params.unsubscribe(client, m.names); }
  void operator()(const bridge::Subscribe&) const {}
  void operator()(const bridge::Unsubscribe&) const {}
  void operator()(const bridge::FetchAsset&) const {}  // assets are the bridge node's, not ParameterBridge's
};

void check_sendable(const bridge::ParameterOutput& out) {
  for (const auto& message : out.messages) {
    if (!nlohmann::json::accept(message.json)) {
      std::fprintf(stderr, "bridge sent a client text that is not JSON: %s\n", message.json.c_str());
      std::abort();
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  bridge::ParameterBridge params;  // fresh per input: no state carried between inputs
  double now_s = 0;
  size_t at = 0;
  while (at + 3 <= size) {
    const uint8_t kind = data[at];
    const size_t length = std::min<size_t>(data[at + 1] | (size_t{data[at + 2]} << 8), size - at - 3);
    const uint8_t* payload = data + at + 3;
    at += 3 + length;
    const ClientId client = (kind >> 1) & 3;
    if (kind & 8) now_s += 0.6;   // past resend_s
    if (kind & 16) now_s += 11;   // past timeout_s
    bridge::ParameterOutput out;
    if (kind & 1) {
      msg::ParamEvent event;
      if (!transport::cdr_decode(payload, length, event)) continue;
      params.on_event(event, now_s, out);
    } else {
      const std::string text(reinterpret_cast<const char*>(payload), length);
      try {
        std::visit(Dispatch{params, client, now_s, out}, bridge::parse_client_message(text));
      } catch (const bridge::ProtocolError& e) {
        out.messages.push_back({client, bridge::status_json(bridge::StatusLevel::kError, e.what())});
      }
    }
    params.tick(now_s, out);
    if (client == 3 && (kind & 32)) params.remove_client(client);
    check_sendable(out);
  }
  return 0;
}
