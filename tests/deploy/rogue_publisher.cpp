// A hostile participant for the secure-mode test (tests/deploy/secure_rogue_test.sh): publishes
// absurd torques on joint_command, answering every joint_state it can see (state_seq = seq, so a
// lockstep plant would take the command as the controller's; and the next seq ahead of time) and also guessing state_seq once per
// millisecond when it sees none. Runs until SIGTERM/SIGINT or --seconds, then prints one line:
//   rogue: writer=created|refused readers_matched=N states_seen=N commands_sent=N
// (readers_matched: the most readers its joint_command writer was ever matched with).
// `writer=refused` means the local middleware refused the joint_command writer (its own
// permissions forbid it); exit status is 0 either way, 2 for bad arguments.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "adaptarm/transport/builtin_backends.hpp"
#include "adaptarm/transport/participant.hpp"

namespace {

using namespace adaptarm;

std::atomic<bool> g_stop{false};
void request_stop(int) { g_stop = true; }

struct Options {
  transport::TransportConfig transport;
  double torque = 1e4;
  int dof = 2;
  double seconds = 0.0;  // 0: until a signal
};

std::optional<Options> parse(int argc, char** argv) {
  Options o;
  o.transport.vendor = transport::default_vendor();
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) return std::nullopt;
    const std::string value = argv[++i];
    if (flag == "--dds") o.transport.vendor = transport::vendor_from_string(value);
    else if (flag == "--domain") o.transport.domain_id = std::stoi(value);
    else if (flag == "--vendor-config") o.transport.vendor_config_file = value;
    else if (flag == "--torque") o.torque = std::stod(value);
    else if (flag == "--dof") o.dof = std::stoi(value);
    else if (flag == "--seconds") o.seconds = std::stod(value);
    else return std::nullopt;
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  transport::register_builtin_backends();
  const std::optional<Options> options = parse(argc, argv);
  if (!options) {
    std::cerr << "usage: rogue_publisher [--dds V] [--domain N] [--vendor-config F] [--torque T] [--dof N] "
                 "[--seconds S]\n";
    return 2;
  }
  std::signal(SIGTERM, request_stop);
  std::signal(SIGINT, request_stop);

  auto participant = transport::make_participant(options->transport);
  // Lockstep QoS (reliable): what the plant's reader expects, so nothing but security stops a match.
  const auto command_qos = transport::TopicTraits<msg::JointCommand>::default_qos(transport::ClockMode::kLockstep, 1e-3);
  const auto state_qos = transport::TopicTraits<msg::JointState>::default_qos(transport::ClockMode::kLockstep, 1e-3);

  std::unique_ptr<transport::Publisher<msg::JointCommand>> command_pub;
  try {
    command_pub = participant->create_publisher<msg::JointCommand>(command_qos);
  } catch (const std::exception& e) {
    std::cerr << "rogue: joint_command writer refused: " << e.what() << '\n';
  }

  std::mutex send_mutex;
  std::uint64_t commands_sent = 0;
  std::uint64_t next_guess = 0;
  std::atomic<std::uint64_t> states_seen{0};
  msg::JointCommand command;
  command.tau.assign(static_cast<std::size_t>(options->dof), options->torque);
  auto send = [&](std::uint64_t state_seq) {
    std::lock_guard<std::mutex> lock(send_mutex);
    command.seq = commands_sent;
    command.state_seq = state_seq;
    command.stamp_ns = static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                      std::chrono::system_clock::now().time_since_epoch())
                                                      .count());
    if (command_pub->publish(command).ok()) ++commands_sent;
    next_guess = state_seq + 1;
  };

  std::unique_ptr<transport::Subscriber<msg::JointState>> state_sub;
  if (command_pub) {
    transport::SubscriberCallbacks<msg::JointState> callbacks;
    callbacks.on_data = [&](const msg::JointState& state) {
      ++states_seen;
      send(state.seq);
      // Also answer the next state before it exists: queued at the plant ahead of the
      // controller's answer, it wins the plant's wait whenever nothing (security) stops it.
      send(state.seq + 1);
    };
    try {
      state_sub = participant->create_subscriber<msg::JointState>(state_qos, std::move(callbacks));
    } catch (const std::exception& e) {
      std::cerr << "rogue: joint_state reader refused: " << e.what() << '\n';
    }
  }

  const auto start = std::chrono::steady_clock::now();
  int most_readers = 0;
  while (!g_stop) {
    if (command_pub) most_readers = std::max(most_readers, command_pub->matched_count());
    if (options->seconds > 0 &&
        std::chrono::steady_clock::now() - start >= std::chrono::duration<double>(options->seconds)) {
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (command_pub && states_seen == 0) {
      std::uint64_t guess;
      {
        std::lock_guard<std::mutex> lock(send_mutex);
        guess = next_guess;
      }
      send(guess);
    }
  }
  state_sub.reset();
  std::cout << "rogue: writer=" << (command_pub ? "created" : "refused") << " readers_matched=" << most_readers
            << " states_seen=" << states_seen << " commands_sent=" << commands_sent << std::endl;
  return 0;
}
