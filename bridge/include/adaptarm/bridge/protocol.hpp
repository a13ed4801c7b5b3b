#pragma once
// The Foxglove WebSocket protocol, subprotocol foxglove.websocket.v1 (the spec of
// github.com/foxglove/ws-protocol, docs/spec.md): the server's JSON and binary messages and the
// client's requests that adaptarm bridge serves. Pure: strings in, strings and structs out.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace adaptarm::bridge {

inline constexpr char kSubprotocol[] = "foxglove.websocket.v1";

/// A malformed or unsupported client message; the text names the field and the value.
class ProtocolError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One advertised topic (`advertise` channel).
struct Channel {
  std::uint32_t id = 0;
  std::string topic;            ///< full DDS topic name ("adaptarm/joint_state")
  std::string encoding;         ///< "cdr"
  std::string schema_name;      ///< "adaptarm::msg::JointState"
  std::string schema;           ///< the self-contained IDL text
  std::string schema_encoding;  ///< "omgidl"
};

enum class StatusLevel { kInfo = 0, kWarning = 1, kError = 2 };

/// A parameter as the bridge exposes it: "<target>.<name>" (e.g. "controller.K") and the values
/// the target holds. One value travels as a number (type float64), several as an array
/// (type float64_array).
struct Parameter {
  std::string name;
  std::vector<double> values;
  std::string units;  ///< as the target declares them; not part of the protocol's parameter
};

std::string server_info_json(std::string_view name, const std::vector<std::string>& capabilities,
                             const std::vector<std::pair<std::string, std::string>>& metadata);
std::string advertise_json(const std::vector<Channel>& channels);
std::string status_json(StatusLevel level, std::string_view message);
/// `id`: the request this answers (getParameters/setParameters), none for an update.
std::string parameter_values_json(const std::vector<Parameter>& parameters, const std::optional<std::string>& id);

/// The live page's GET /parameters.json: [{"name", "value", "units"}] (the protocol's parameter
/// has no units).
std::string parameters_with_units_json(const std::vector<Parameter>& parameters);

/// Binary "message data" frame: opcode 0x01, uint32 subscription id, uint64 timestamp [ns],
/// then the payload unchanged. Replaces `out` (its capacity is reused).
void encode_message_data(std::uint32_t subscription_id, std::uint64_t timestamp_ns, const std::uint8_t* payload,
                         std::size_t size, std::vector<std::uint8_t>& out);
inline constexpr std::size_t kMessageDataHeaderSize = 1 + 4 + 8;

// ---- client → server --------------------------------------------------------------------------

struct Subscribe {
  struct Subscription {
    std::uint32_t id = 0;
    std::uint32_t channel_id = 0;
  };
  std::vector<Subscription> subscriptions;
};
struct Unsubscribe {
  std::vector<std::uint32_t> subscription_ids;
};
struct GetParameters {
  std::vector<std::string> names;  ///< empty: all
  std::optional<std::string> id;
};
struct SetParameters {
  struct Item {
    std::string name;
    /// The requested values; empty with `error` set when the value is not a number, a boolean
    /// or an array of numbers (the bridge refuses it, the target never sees it).
    std::vector<double> values;
    std::string error;
  };
  std::vector<Item> parameters;
  std::optional<std::string> id;
};
struct SubscribeParameterUpdates {
  std::vector<std::string> names;
};
struct UnsubscribeParameterUpdates {
  std::vector<std::string> names;
};

/// The assets capability: a file the client needs (a mesh a URDF names), by URI.
struct FetchAsset {
  std::string uri;
  std::uint32_t request_id = 0;
};

using ClientMessage = std::variant<Subscribe, Unsubscribe, GetParameters, SetParameters, SubscribeParameterUpdates,
                                   UnsubscribeParameterUpdates, FetchAsset>;

/// Binary "fetch asset response": opcode 0x04, uint32 request id, uint8 status (0 the asset
/// follows, 1 `error` says why not), uint32 error length, the error text, then the data.
std::vector<std::uint8_t> fetch_asset_response(std::uint32_t request_id, const std::string& error,
                                               const std::vector<std::uint8_t>& data);

/// Parses one text message of a client. Throws ProtocolError for bad JSON, a missing or
/// ill-typed field, or an op this server does not support (naming it).
ClientMessage parse_client_message(std::string_view text);

}  // namespace adaptarm::bridge
