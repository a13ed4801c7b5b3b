// adaptarm bridge: the running stack in Foxglove (SPEC §12): topics live over the Foxglove
// WebSocket protocol, gains retuned from its Parameters panel.
#include <spdlog/spdlog.h>

#include "adaptarm/bridge/bridge_node.hpp"
#include "commands.hpp"
#include "stack_options.hpp"

namespace adaptarm::cli {

void register_bridge(CLI::App& app, std::function<int()>& run) {
  struct Options {
    StackOptions stack;
    bridge::BridgeNodeConfig bridge;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("bridge", "Serves the stack's topics and parameters to Foxglove (WebSocket, foxglove.websocket.v1)");
  o->stack.add_to(*cmd, "");
  cmd->add_option("--address", o->bridge.address,
                  "Address to listen on (0.0.0.0: every interface — anyone who reaches it can retune the arm)")
      ->capture_default_str();
  cmd->add_option("--port", o->bridge.port, "TCP port (0: any free port, logged)")->capture_default_str();
  cmd->add_option("--client-queue", o->bridge.client_queue,
                  "Messages queued per client before the oldest are dropped")
      ->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_flag("--reliable", o->bridge.reliable,
                "Read topics reliably: every sample reaches the clients, but a slow bridge slows a lockstep stack");
  cmd->add_flag("--ros2-joint-states", o->bridge.ros2_joint_states,
                "Also serve ROS 2's rt/joint_states (the plant's --ros2-joint-states)");
  cmd->add_option("--param-timeout", o->bridge.param_timeout_s, "Seconds to wait for a parameter target's answer")
      ->check(CLI::PositiveNumber)->capture_default_str();
  cmd->callback([o, &run] {
    run = [o] {
      o->stack.start_process();
      o->bridge.stack = o->stack.stack();
      auto participant = o->stack.participant();
      auto node = std::make_unique<bridge::BridgeNode>(o->bridge, *participant);
      const int rc = node->run(nodes::ShutdownFlag::flag());
      node.reset();
      participant.reset();
      return rc;
    };
  });
}

}  // namespace adaptarm::cli
