// Foxglove's parameters capability over param_request / param_event: what the targets answer is
// what the client sees; a refused value comes back unchanged.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "adaptarm/bridge/parameter_bridge.hpp"

namespace adaptarm::bridge {
namespace {

using nlohmann::json;

msg::ParamEvent controller_set(std::vector<double> K, std::uint64_t request_id = 0, bool accepted = true,
                               std::string reason = "") {
  msg::ParamEvent ev;
  ev.request_id = request_id;
  ev.target = "controller";
  ev.name = request_id == 0 ? "" : "K";
  ev.accepted = accepted;
  ev.reason = std::move(reason);
  ev.parameters = {{"K", std::move(K), "N·m·s/rad"}, {"lambda", {5, 5}, "1/s"}};
  return ev;
}

json only_message(const ParameterOutput& out, ClientId client) {
  EXPECT_EQ(out.messages.size(), 1u);
  if (out.messages.empty()) return json();
  EXPECT_EQ(out.messages[0].client, client);
  return json::parse(out.messages[0].json);
}

class ParameterBridgeTest : public ::testing::Test {
 protected:
  ParameterBridge bridge{ParameterBridgeOptions{0.5, 10, 100}};
  void SetUp() override {
    ParameterOutput out;
    bridge.on_event(controller_set({20, 20}), 0, out);
    EXPECT_TRUE(out.messages.empty());  // nobody subscribed yet
  }
};

TEST_F(ParameterBridgeTest, GetAnswersFromTheTargetsLastSet) {
  ParameterOutput out;
  bridge.on_get(1, GetParameters{{}, "all"}, out);
  const json all = only_message(out, 1);
  EXPECT_EQ(all["id"], "all");
  ASSERT_EQ(all["parameters"].size(), 2u);
  EXPECT_EQ(all["parameters"][0]["name"], "controller.K");
  EXPECT_EQ(all["parameters"][0]["value"], json::array({20.0, 20.0}));
  ParameterOutput one;
  bridge.on_get(1, GetParameters{{"controller.lambda", "controller.nope"}, std::nullopt}, one);
  const json j = only_message(one, 1);
  ASSERT_EQ(j["parameters"].size(), 1u);
  EXPECT_EQ(j["parameters"][0]["name"], "controller.lambda");
}

TEST_F(ParameterBridgeTest, AcceptedSetRepliesWithTheNewValueAndUpdatesSubscribers) {
  bridge.subscribe(2, {"controller.K"});
  ParameterOutput sent;
  bridge.on_set(1, SetParameters{{{"controller.K", {30, 30}, ""}}, "s1"}, 0, sent);
  ASSERT_EQ(sent.requests.size(), 1u);
  EXPECT_EQ(sent.requests[0].request_id, 100u);
  EXPECT_EQ(sent.requests[0].target, "controller");
  EXPECT_EQ(sent.requests[0].name, "K");
  EXPECT_EQ(sent.requests[0].values, (std::vector<double>{30, 30}));
  EXPECT_TRUE(sent.messages.empty());  // the answer is the target's

  ParameterOutput answered;
  msg::ParamEvent applied = controller_set({30, 30}, 100);
  applied.applied_at_seq = 4211;
  bridge.on_event(applied, 0.1, answered);
  ASSERT_EQ(answered.messages.size(), 3u);
  const json update = json::parse(answered.messages[0].json);  // subscriber 2, no id
  EXPECT_EQ(answered.messages[0].client, 2u);
  EXPECT_FALSE(update.contains("id"));
  EXPECT_EQ(update["parameters"][0]["value"], json::array({30.0, 30.0}));
  // The setter hears the step it took effect at (as `adaptarm param set` prints it), then the reply.
  const json accepted = json::parse(answered.messages[1].json);
  EXPECT_EQ(answered.messages[1].client, 1u);
  EXPECT_EQ(accepted["op"], "status");
  EXPECT_EQ(accepted["level"], 0);
  EXPECT_EQ(accepted["message"], "accepted: controller.K = [30, 30] N·m·s/rad, applied at step 4211");
  const json reply = json::parse(answered.messages[2].json);
  EXPECT_EQ(answered.messages[2].client, 1u);
  EXPECT_EQ(reply["id"], "s1");
  EXPECT_EQ(reply["parameters"][0]["name"], "controller.K");
  EXPECT_EQ(reply["parameters"][0]["value"], json::array({30.0, 30.0}));
  EXPECT_EQ(bridge.pending_count(), 0u);
}

TEST_F(ParameterBridgeTest, RefusedSetRepliesWithTheUnchangedValueAndTheTargetsReason) {
  ParameterOutput sent;
  bridge.on_set(1, SetParameters{{{"controller.K", {-1}, ""}}, "s2"}, 0, sent);
  ASSERT_EQ(sent.requests.size(), 1u);
  ParameterOutput answered;
  bridge.on_event(controller_set({20, 20}, sent.requests[0].request_id, false, "K = [-1]: must be > 0"), 0.1, answered);
  ASSERT_EQ(answered.messages.size(), 2u);
  const json status = json::parse(answered.messages[0].json);
  EXPECT_EQ(status["op"], "status");
  EXPECT_EQ(status["level"], 2);
  EXPECT_EQ(status["message"], "refused: K = [-1]: must be > 0");
  const json reply = json::parse(answered.messages[1].json);
  EXPECT_EQ(reply["id"], "s2");
  EXPECT_EQ(reply["parameters"][0]["value"], json::array({20.0, 20.0}));
}

TEST_F(ParameterBridgeTest, ValuesTheTargetCannotTakeAreRefusedHereWithoutARequest) {
  ParameterOutput out;
  bridge.on_set(1, SetParameters{{{"controller.K", {}, "controller.K: value must be a number, a boolean or an array of numbers, got \"x\""},
                                  {"K", {1}, ""}},
                                 "s3"},
                0, out);
  EXPECT_TRUE(out.requests.empty());
  ASSERT_EQ(out.messages.size(), 3u);
  EXPECT_EQ(json::parse(out.messages[0].json)["message"],
            "refused: controller.K: value must be a number, a boolean or an array of numbers, got \"x\"");
  EXPECT_EQ(json::parse(out.messages[1].json)["message"],
            "refused: 'K': parameter names are <target>.<name>, e.g. controller.K");
  const json reply = json::parse(out.messages[2].json);
  EXPECT_EQ(reply["id"], "s3");
  ASSERT_EQ(reply["parameters"].size(), 1u);  // the current K; "K" names nothing
  EXPECT_EQ(reply["parameters"][0]["value"], json::array({20.0, 20.0}));
}

TEST_F(ParameterBridgeTest, UnansweredRequestsAreResentThenTimedOut) {
  ParameterOutput sent;
  bridge.on_set(1, SetParameters{{{"plant.damping", {3}, ""}}, "s4"}, 0, sent);
  ParameterOutput early;
  bridge.tick(0.4, early);
  EXPECT_TRUE(early.requests.empty());
  ParameterOutput resend;
  bridge.tick(0.5, resend);
  ASSERT_EQ(resend.requests.size(), 1u);
  EXPECT_EQ(resend.requests[0].request_id, sent.requests[0].request_id);  // same id: applied once
  ParameterOutput expired;
  bridge.tick(10.0, expired);
  ASSERT_EQ(expired.messages.size(), 2u);
  EXPECT_EQ(json::parse(expired.messages[0].json)["message"],
            "plant.damping: no answer from 'plant' within 10 s (is it running, on this domain/prefix?)");
  const json reply = json::parse(expired.messages[1].json);
  EXPECT_EQ(reply["id"], "s4");
  EXPECT_TRUE(reply["parameters"].empty());
  EXPECT_EQ(bridge.pending_count(), 0u);
}

TEST_F(ParameterBridgeTest, AnotherClientsChangeReachesSubscribersOnly) {
  bridge.subscribe(3, {"controller.lambda"});
  bridge.subscribe(4, {"controller.K"});
  ParameterOutput out;
  bridge.on_event(controller_set({25, 25}, 999), 0, out);  // e.g. `adaptarm param set`
  ASSERT_EQ(out.messages.size(), 1u);
  EXPECT_EQ(out.messages[0].client, 4u);
  bridge.remove_client(4);
  ParameterOutput after;
  bridge.on_event(controller_set({26, 26}), 0, after);
  EXPECT_TRUE(after.messages.empty());
}

}  // namespace
}  // namespace adaptarm::bridge
