// adaptarm bridge: the running stack in Foxglove (SPEC §12): topics live over the Foxglove
// WebSocket protocol, gains retuned from its Parameters panel.
#include <spdlog/spdlog.h>

#include <filesystem>

#include "adaptarm/bridge/bridge_node.hpp"
#include "adaptarm/frames/robot_frames.hpp"
#include "commands.hpp"
#include "launch_stack.hpp"
#include "stack_options.hpp"

namespace adaptarm::cli {
namespace {

// The live page: installed beside the configs (<prefix>/share/adaptarm/web), or this build
// tree's bundle (web/ built by npm + esbuild); empty when neither is there.
std::string default_web_root() {
  namespace fs = std::filesystem;
  const fs::path installed = fs::path(self_executable()).parent_path() / "../share/adaptarm/web";
  for (const fs::path& p : {installed, fs::path(ADAPTARM_WEB_BUILD_DIR)}) {
    if (fs::exists(p / "index.html")) return fs::canonical(p).string();
  }
  return {};
}

}  // namespace

void register_bridge(CLI::App& app, std::function<int()>& run) {
  struct Options {
    StackOptions stack;
    bridge::BridgeNodeConfig bridge;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("bridge", "Serves the stack's topics and parameters to Foxglove (WebSocket, foxglove.websocket.v1)");
  o->stack.add_to(*cmd, "", StackOptions::Verb::kTool);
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
  cmd->add_option("--web-root", o->bridge.web_root,
                  "Directory of the live page served at http://ADDRESS:PORT/ (default: the installed or built one)");
  cmd->callback([o, &run] {
    run = [o] {
      o->stack.start_process();
      o->bridge.stack = o->stack.stack();
      if (o->bridge.web_root.empty()) o->bridge.web_root = default_web_root();
      if (o->bridge.web_root.empty()) spdlog::warn("bridge: the live page is not built or installed: no page over HTTP");
      // The arm's frames and description come with the run (or --robot); a bridge given neither
      // serves the topics only.
      if (!o->stack.run_file.empty() || !o->stack.robot_file.empty()) {
        const config::RobotConfig robot = o->stack.robot();
        o->bridge.frames = std::make_shared<const frames::ArmFrames>(frames::robot_frames(robot));
        if (robot.model == "urdf") o->bridge.urdf_dir = std::filesystem::path(robot.urdf_file).parent_path().string();
      }
      auto participant = o->stack.participant();
      auto node = std::make_unique<bridge::BridgeNode>(o->bridge, *participant);
      const int rc = node->run(stack::ShutdownFlag::flag());
      node.reset();
      participant.reset();
      return rc;
    };
  });
}

}  // namespace adaptarm::cli
