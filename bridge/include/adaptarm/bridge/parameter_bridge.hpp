#pragma once
// Foxglove's parameters capability mapped onto param_request / param_event (SPEC §5, §12).
// The targets (controller, plant, supervisor) validate and refuse exactly as for `adaptarm param`;
// this class only translates, remembers each target's last published set, re-sends unanswered
// requests and gives up after a timeout. No I/O: the caller publishes `requests` and sends
// `messages`; time is passed in (steady seconds).

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "adaptarm/bridge/protocol.hpp"
#include "adaptarm/transport/messages.hpp"

namespace adaptarm::bridge {

using ClientId = std::uint64_t;

struct ParameterOutput {
  std::vector<msg::ParamRequest> requests;  ///< to publish on param_request
  struct ToClient {
    ClientId client = 0;
    std::string json;
  };
  std::vector<ToClient> messages;  ///< parameterValues / status texts
};

struct ParameterBridgeOptions {
  double resend_s = 0.5;   ///< like `adaptarm param`: a request written before the target matched is lost
  double timeout_s = 10;   ///< then the client gets an error status and the unchanged value
  std::uint64_t first_request_id = 1;  ///< ids count up from here (random per process, so two bridges differ)
};

class ParameterBridge {
 public:
  explicit ParameterBridge(ParameterBridgeOptions options = {});

  void on_get(ClientId client, const GetParameters& get, ParameterOutput& out) const;
  /// Bad values and names are refused here (status + the current value, if any); every other
  /// item becomes one ParamRequest that its target validates.
  void on_set(ClientId client, const SetParameters& set, double now_s, ParameterOutput& out);
  void subscribe(ClientId client, const std::vector<std::string>& names);
  void unsubscribe(ClientId client, const std::vector<std::string>& names);
  void remove_client(ClientId client);

  /// A param_event of any target: updates its set, tells subscribed clients what changed, and
  /// completes the request it answers (refusal: error status with the target's reason; the reply
  /// carries the value the target now holds, i.e. unchanged).
  void on_event(const msg::ParamEvent& event, double now_s, ParameterOutput& out);
  /// Re-sends unanswered requests, times out old ones.
  void tick(double now_s, ParameterOutput& out);

  /// Every parameter of every target seen so far, "<target>.<name>", sorted.
  std::vector<Parameter> all() const;
  std::size_t pending_count() const { return pending_.size(); }

 private:
  struct Pending {
    msg::ParamRequest request;
    std::uint64_t group = 0;
    double sent_s = 0, first_sent_s = 0;
  };
  struct Group {  // one setParameters: answered when all its requests are
    ClientId client = 0;
    std::optional<std::string> reply_id;
    std::vector<std::string> names;
    std::size_t open = 0;
  };
  std::optional<Parameter> current(const std::string& full_name) const;
  void close_request(std::uint64_t group_id, ParameterOutput& out);

  ParameterBridgeOptions options_;
  std::uint64_t next_request_id_;
  std::uint64_t next_group_ = 1;
  std::map<std::string, std::vector<msg::Parameter>> sets_;  // target -> its last published set
  std::map<std::uint64_t, Pending> pending_;                 // by request id
  std::map<std::uint64_t, Group> groups_;
  std::map<ClientId, std::set<std::string>> subscriptions_;
};

/// "controller.K" -> {"controller", "K"}; nullopt without a '.' or with an empty part.
std::optional<std::pair<std::string, std::string>> split_parameter_name(const std::string& full_name);

}  // namespace adaptarm::bridge
