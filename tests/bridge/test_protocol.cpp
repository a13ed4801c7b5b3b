// The Foxglove WebSocket protocol texts and frames, and the per-client drop-oldest queue.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "adaptarm/bridge/client_queue.hpp"
#include "adaptarm/bridge/protocol.hpp"

namespace adaptarm::bridge {
namespace {

using nlohmann::json;

TEST(Protocol, ServerInfoAndAdvertiseCarryTheSpecFields) {
  const json info = json::parse(server_info_json("adaptarm bridge", {"parameters", "parametersSubscribe"}, {{"domain", "7"}}));
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["capabilities"], json::array({"parameters", "parametersSubscribe"}));
  EXPECT_EQ(info["metadata"]["domain"], "7");

  Channel ch{3, "adaptarm/joint_state", "cdr", "adaptarm::msg::JointState", "module adaptarm {};", "omgidl"};
  const json adv = json::parse(advertise_json({ch}));
  EXPECT_EQ(adv["op"], "advertise");
  ASSERT_EQ(adv["channels"].size(), 1u);
  const json& c = adv["channels"][0];
  EXPECT_EQ(c["id"], 3);
  EXPECT_EQ(c["topic"], "adaptarm/joint_state");
  EXPECT_EQ(c["encoding"], "cdr");
  EXPECT_EQ(c["schemaName"], "adaptarm::msg::JointState");
  EXPECT_EQ(c["schemaEncoding"], "omgidl");
  EXPECT_EQ(c["schema"], "module adaptarm {};");
}

TEST(Protocol, MessageDataFrameIsOpcodeSubscriptionTimestampThenPayloadUnchanged) {
  const std::uint8_t payload[] = {0x00, 0x01, 0x00, 0x00, 0xaa, 0xbb};
  std::vector<std::uint8_t> frame;
  encode_message_data(0x01020304u, 0x1122334455667788ull, payload, sizeof payload, frame);
  const std::vector<std::uint8_t> expected = {0x01, 0x04, 0x03, 0x02, 0x01, 0x88, 0x77, 0x66, 0x55,
                                              0x44, 0x33, 0x22, 0x11, 0x00, 0x01, 0x00, 0x00, 0xaa, 0xbb};
  EXPECT_EQ(frame, expected);
}

TEST(Protocol, ParameterValuesUseNumberForOneValueAndArrayForSeveral) {
  const json j = json::parse(
      parameter_values_json({{"controller.K", {30, 20}, "N·m·s/rad"}, {"controller.freeze_adaptation", {1}, ""}}, "req-1"));
  EXPECT_EQ(j["op"], "parameterValues");
  EXPECT_EQ(j["id"], "req-1");
  EXPECT_EQ(j["parameters"][0]["value"], json::array({30.0, 20.0}));
  EXPECT_EQ(j["parameters"][0]["type"], "float64_array");
  EXPECT_EQ(j["parameters"][1]["value"], 1.0);
  EXPECT_EQ(j["parameters"][1]["type"], "float64");
  EXPECT_FALSE(json::parse(parameter_values_json({}, std::nullopt)).contains("id"));
  EXPECT_FALSE(j["parameters"][0].contains("units"));  // not a field of the protocol's parameter
}

// The live page's GET /parameters.json: the same values, with the units the protocol lacks.
TEST(Protocol, ParametersWithUnitsCarryTheTargetsUnits) {
  const json j = json::parse(parameters_with_units_json({{"controller.K", {30, 20}, "N·m·s/rad"}, {"controller.phi", {0.05}, "rad/s"}}));
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0]["name"], "controller.K");
  EXPECT_EQ(j[0]["value"], json::array({30.0, 20.0}));
  EXPECT_EQ(j[0]["units"], "N·m·s/rad");
  EXPECT_EQ(j[1]["value"], 0.05);
  EXPECT_EQ(j[1]["units"], "rad/s");
}

TEST(Protocol, FetchAssetRequestAndResponse) {
  const auto f = std::get<FetchAsset>(parse_client_message(R"({"op":"fetchAsset","uri":"meshes/a.stl","requestId":9})"));
  EXPECT_EQ(f.uri, "meshes/a.stl");
  EXPECT_EQ(f.request_id, 9u);
  EXPECT_THROW(parse_client_message(R"({"op":"fetchAsset","uri":3,"requestId":9})"), ProtocolError);
  // opcode 4, request id, status 0, error length 0, the data
  EXPECT_EQ(fetch_asset_response(9, "", {0xaa, 0xbb}),
            (std::vector<std::uint8_t>{0x04, 9, 0, 0, 0, 0, 0, 0, 0, 0, 0xaa, 0xbb}));
  // status 1, the reason, no data
  EXPECT_EQ(fetch_asset_response(1, "no", {0xaa}), (std::vector<std::uint8_t>{0x04, 1, 0, 0, 0, 1, 2, 0, 0, 0, 'n', 'o'}));
}

// Text from the DDS side (a refusal's reason, a parameter name) need not be UTF-8: the message
// still goes out, as valid JSON, the bad bytes replaced by U+FFFD.
TEST(Protocol, OutgoingTextThatIsNotUtf8IsSentWithReplacementCharacters) {
  const json status = json::parse(status_json(StatusLevel::kError, "refused: unknown parameter 'K\xff'"));
  EXPECT_EQ(status["message"], "refused: unknown parameter 'K\xEF\xBF\xBD'");
  const json values = json::parse(parameter_values_json({{"controller.\xC0", {1}, ""}}, "id-\xE2"));
  EXPECT_EQ(values["parameters"][0]["name"], "controller.\xEF\xBF\xBD");
  EXPECT_EQ(values["id"], "id-\xEF\xBF\xBD");
}

TEST(Protocol, ParsesTheClientRequests) {
  auto sub = std::get<Subscribe>(parse_client_message(R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":1},{"id":5,"channelId":3}]})"));
  ASSERT_EQ(sub.subscriptions.size(), 2u);
  EXPECT_EQ(sub.subscriptions[1].id, 5u);
  EXPECT_EQ(sub.subscriptions[1].channel_id, 3u);
  auto unsub = std::get<Unsubscribe>(parse_client_message(R"({"op":"unsubscribe","subscriptionIds":[5]})"));
  EXPECT_EQ(unsub.subscription_ids, std::vector<std::uint32_t>{5});
  auto get = std::get<GetParameters>(parse_client_message(R"({"op":"getParameters","parameterNames":[],"id":"g"})"));
  EXPECT_TRUE(get.names.empty());
  EXPECT_EQ(get.id, "g");
  auto set = std::get<SetParameters>(parse_client_message(
      R"({"op":"setParameters","parameters":[{"name":"controller.K","value":[30,30]},{"name":"controller.lambda","value":4},
          {"name":"controller.freeze_adaptation","value":true},{"name":"controller.K","value":"fast"}]})"));
  ASSERT_EQ(set.parameters.size(), 4u);
  EXPECT_EQ(set.parameters[0].values, (std::vector<double>{30, 30}));
  EXPECT_EQ(set.parameters[1].values, (std::vector<double>{4}));
  EXPECT_EQ(set.parameters[2].values, (std::vector<double>{1}));
  EXPECT_TRUE(set.parameters[3].values.empty());
  EXPECT_EQ(set.parameters[3].error, R"(controller.K: value must be a number, a boolean or an array of numbers, got "fast")");
  EXPECT_FALSE(set.id.has_value());
  auto updates = std::get<SubscribeParameterUpdates>(
      parse_client_message(R"({"op":"subscribeParameterUpdates","parameterNames":["controller.K"]})"));
  EXPECT_EQ(updates.names, std::vector<std::string>{"controller.K"});
}

TEST(Protocol, BadClientMessagesNameTheField) {
  auto message_of = [](const char* text) {
    try {
      parse_client_message(text);
    } catch (const ProtocolError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message_of("{nope"), "client message is not JSON: {nope");
  EXPECT_EQ(message_of(R"({"op":"subscribe"})"), "subscribe: missing field 'subscriptions'");
  EXPECT_EQ(message_of(R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})"),
            "subscribe.id: expected an unsigned 32-bit integer, got -1");
  EXPECT_EQ(message_of(R"({"op":"getParameters","parameterNames":[3]})"), "getParameters.parameterNames: expected strings, got 3");
  EXPECT_NE(message_of(R"({"op":"advertise","channels":[]})").find("'advertise' is not supported"), std::string::npos);
}

TEST(ClientQueue, DropsTheOldestWhenFullAndCountsIt) {
  ClientQueue q(2);
  for (std::uint8_t i = 1; i <= 5; ++i) {
    std::vector<std::uint8_t> frame{i};
    q.push(frame);
  }
  EXPECT_EQ(q.size(), 2u);
  EXPECT_EQ(q.dropped(), 3u);
  EXPECT_EQ(q.pushed(), 5u);
  EXPECT_EQ(q.pop(), std::vector<std::uint8_t>{4});
  EXPECT_EQ(q.pop(), std::vector<std::uint8_t>{5});
  EXPECT_TRUE(q.empty());
}

}  // namespace
}  // namespace adaptarm::bridge
