#include "adaptarm/bridge/protocol.hpp"

#include <nlohmann/json.hpp>

namespace adaptarm::bridge {
namespace {

using nlohmann::json;

// Every outgoing text. Its strings can come from the DDS side (a refusal's reason, a parameter
// name echoed back), where nothing promises UTF-8: invalid bytes become U+FFFD instead of making
// dump() throw out of the bridge.
std::string serialize(const json& message) { return message.dump(-1, ' ', false, json::error_handler_t::replace); }

json parameter_json(const Parameter& p) {
  json j{{"name", p.name}};
  if (p.values.size() == 1) {
    j["value"] = p.values.front();
    j["type"] = "float64";
  } else {
    j["value"] = p.values;
    j["type"] = "float64_array";
  }
  return j;
}

const json& field(const json& object, const char* name, const std::string& op) {
  const auto it = object.find(name);
  if (it == object.end()) throw ProtocolError(op + ": missing field '" + name + "'");
  return *it;
}

const json& array_field(const json& object, const char* name, const std::string& op) {
  const json& list = field(object, name, op);
  if (!list.is_array()) throw ProtocolError(op + "." + name + ": expected an array, got " + list.dump());
  return list;
}

std::vector<std::string> string_list(const json& object, const char* name, const std::string& op) {
  const json& list = array_field(object, name, op);
  std::vector<std::string> out;
  for (const json& item : list) {
    if (!item.is_string()) throw ProtocolError(op + "." + name + ": expected strings, got " + item.dump());
    out.push_back(item.get<std::string>());
  }
  return out;
}

std::uint32_t id_field(const json& object, const char* name, const std::string& op) {
  const json& v = field(object, name, op);
  if (!v.is_number_unsigned() || v.get<std::uint64_t>() > 0xffffffffu) {
    throw ProtocolError(op + "." + name + ": expected an unsigned 32-bit integer, got " + v.dump());
  }
  return v.get<std::uint32_t>();
}

std::optional<std::string> optional_id(const json& object, const std::string& op) {
  const auto it = object.find("id");
  if (it == object.end() || it->is_null()) return std::nullopt;
  if (!it->is_string()) throw ProtocolError(op + ".id: expected a string, got " + it->dump());
  return it->get<std::string>();
}

SetParameters::Item set_item(const json& p) {
  SetParameters::Item item;
  if (!p.is_object()) throw ProtocolError("setParameters.parameters: expected objects, got " + p.dump());
  const json& name = field(p, "name", "setParameters.parameters[]");
  if (!name.is_string()) throw ProtocolError("setParameters.parameters[].name: expected a string, got " + name.dump());
  item.name = name.get<std::string>();
  const auto value = p.find("value");
  const auto refuse = [&](const json& v) {
    item.values.clear();
    item.error = item.name + ": value must be a number, a boolean or an array of numbers, got " +
                 (v.is_null() ? std::string("nothing") : v.dump());
  };
  if (value == p.end() || value->is_null()) {
    refuse(json());  // "delete parameter": adaptarm parameters cannot be removed
  } else if (value->is_boolean()) {
    item.values = {value->get<bool>() ? 1.0 : 0.0};
  } else if (value->is_number()) {
    item.values = {value->get<double>()};
  } else if (value->is_array()) {
    for (const json& v : *value) {
      if (!v.is_number()) {
        refuse(*value);
        break;
      }
      item.values.push_back(v.get<double>());
    }
    if (value->empty()) refuse(*value);
  } else {
    refuse(*value);
  }
  return item;
}

}  // namespace

std::string server_info_json(std::string_view name, const std::vector<std::string>& capabilities,
                             const std::vector<std::pair<std::string, std::string>>& metadata) {
  json meta = json::object();
  for (const auto& [k, v] : metadata) meta[k] = v;
  return serialize(json{{"op", "serverInfo"},
                        {"name", name},
                        {"capabilities", capabilities},
                        {"supportedEncodings", json::array()},
                        {"metadata", meta}});
}

std::string advertise_json(const std::vector<Channel>& channels) {
  json list = json::array();
  for (const Channel& c : channels) {
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", c.schema_encoding}});
  }
  return serialize(json{{"op", "advertise"}, {"channels", list}});
}

std::string status_json(StatusLevel level, std::string_view message) {
  return serialize(json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}});
}

std::string parameter_values_json(const std::vector<Parameter>& parameters, const std::optional<std::string>& id) {
  json list = json::array();
  for (const Parameter& p : parameters) list.push_back(parameter_json(p));
  json j{{"op", "parameterValues"}, {"parameters", list}};
  if (id) j["id"] = *id;
  return serialize(j);
}

std::string parameters_with_units_json(const std::vector<Parameter>& parameters) {
  json list = json::array();
  for (const Parameter& p : parameters) {
    json j = parameter_json(p);
    j["units"] = p.units;
    list.push_back(j);
  }
  return serialize(list);
}

void encode_message_data(std::uint32_t subscription_id, std::uint64_t timestamp_ns, const std::uint8_t* payload,
                         std::size_t size, std::vector<std::uint8_t>& out) {
  out.resize(kMessageDataHeaderSize + size);
  out[0] = 0x01;
  for (int i = 0; i < 4; ++i) out[1 + i] = static_cast<std::uint8_t>(subscription_id >> (8 * i));
  for (int i = 0; i < 8; ++i) out[5 + i] = static_cast<std::uint8_t>(timestamp_ns >> (8 * i));
  if (size > 0) std::copy(payload, payload + size, out.begin() + kMessageDataHeaderSize);
}

std::vector<std::uint8_t> fetch_asset_response(std::uint32_t request_id, const std::string& error,
                                               const std::vector<std::uint8_t>& data) {
  std::vector<std::uint8_t> out{0x04};
  const auto put_u32 = [&](std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  };
  put_u32(request_id);
  out.push_back(error.empty() ? 0 : 1);
  put_u32(static_cast<std::uint32_t>(error.size()));
  out.insert(out.end(), error.begin(), error.end());
  if (error.empty()) out.insert(out.end(), data.begin(), data.end());
  return out;
}

ClientMessage parse_client_message(std::string_view text) {
  const json j = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) throw ProtocolError("client message is not JSON: " + std::string(text.substr(0, 200)));
  if (!j.is_object()) throw ProtocolError("client message: expected a JSON object, got " + j.dump().substr(0, 200));
  const json& op_field = field(j, "op", "client message");
  if (!op_field.is_string()) throw ProtocolError("client message.op: expected a string, got " + op_field.dump());
  const std::string op = op_field.get<std::string>();
  if (op == "subscribe") {
    Subscribe s;
    for (const json& sub : array_field(j, "subscriptions", op)) {
      if (!sub.is_object()) throw ProtocolError("subscribe.subscriptions: expected objects, got " + sub.dump());
      s.subscriptions.push_back({id_field(sub, "id", "subscribe"), id_field(sub, "channelId", "subscribe")});
    }
    return s;
  }
  if (op == "unsubscribe") {
    Unsubscribe u;
    for (const json& id : array_field(j, "subscriptionIds", op)) {
      if (!id.is_number_unsigned()) throw ProtocolError("unsubscribe.subscriptionIds: expected integers, got " + id.dump());
      u.subscription_ids.push_back(id.get<std::uint32_t>());
    }
    return u;
  }
  if (op == "getParameters") return GetParameters{string_list(j, "parameterNames", op), optional_id(j, op)};
  if (op == "setParameters") {
    SetParameters s;
    for (const json& p : array_field(j, "parameters", op)) s.parameters.push_back(set_item(p));
    s.id = optional_id(j, op);
    return s;
  }
  if (op == "subscribeParameterUpdates") return SubscribeParameterUpdates{string_list(j, "parameterNames", op)};
  if (op == "unsubscribeParameterUpdates") return UnsubscribeParameterUpdates{string_list(j, "parameterNames", op)};
  if (op == "fetchAsset") {
    const json& uri = field(j, "uri", op);
    if (!uri.is_string()) throw ProtocolError("fetchAsset.uri: expected a string, got " + uri.dump());
    return FetchAsset{uri.get<std::string>(), id_field(j, "requestId", op)};
  }
  throw ProtocolError("client message.op: '" + op +
                      "' is not supported (this server offers subscribe, unsubscribe, getParameters, "
                      "setParameters, subscribeParameterUpdates, unsubscribeParameterUpdates, fetchAsset)");
}

}  // namespace adaptarm::bridge
