// Bare ping-pong through adaptarm::transport with the lockstep loop's message types and QoS:
// JointState (ping -> pong) answered by JointCommand (pong -> ping), with the lockstep stack's QoS.
// Two processes, one per role:
//   bench_pingpong --role pong --dds cyclonedds --domain 42 --seconds 8 &
//   bench_pingpong --role ping --dds fastdds    --domain 42 --seconds 5
// Ping waits for each reply on Subscriber::wait_for_data (the lockstep plant's wait) and prints
// round trips/s and the median / p99 round-trip time. Pong answers from its on_data callback.

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "adaptarm/nodes/node_support.hpp"
#include "adaptarm/transport/builtin_backends.hpp"
#include "adaptarm/transport/participant.hpp"

namespace {

using namespace adaptarm;
using namespace adaptarm::transport;
using Clock = std::chrono::steady_clock;

struct Options {
  std::string role;
  Vendor vendor = Vendor::kInMemory;
  int domain = 0;
  double seconds = 5.0;
  int joints = 7;
  int warmup = 200;
  std::string vendor_config;  // TransportConfig::vendor_config_file
  std::string wait = "thread";  // ping: "thread" (wait_for_data) or "callback" (answer in on_data)
};

Options parse(int argc, char** argv) {
  Options options;
  options.vendor = default_vendor();
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) throw std::invalid_argument(flag + ": missing value");
    const std::string value = argv[++i];
    if (flag == "--role") options.role = value;
    else if (flag == "--dds") options.vendor = vendor_from_string(value);
    else if (flag == "--domain") options.domain = std::stoi(value);
    else if (flag == "--seconds") options.seconds = std::stod(value);
    else if (flag == "--joints") options.joints = std::stoi(value);
    else if (flag == "--warmup") options.warmup = std::stoi(value);
    else if (flag == "--vendor-config") options.vendor_config = value;
    else if (flag == "--wait") options.wait = value;
    else throw std::invalid_argument("unknown flag '" + flag + "'");
  }
  if (options.role != "ping" && options.role != "pong") {
    throw std::invalid_argument("--role: expected 'ping' or 'pong', got '" + options.role + "'");
  }
  return options;
}

// Exactly the QoS of a lockstep stack (SPEC §10 compares like with like): the loop writers'
// recorded_qos (reliable, transient-local, keep-last 16384) and the loop readers' loop_reader_qos
// (best-effort, volatile, with the lockstep deadline watchdog). A best-effort reader does not
// get a lost sample repaired: the ping sends the next state after kLostReply, as the lockstep
// plant re-sends an unanswered one, and counts it (timeouts=).
const adaptarm::stack::StackSettings kLockstep{};
QosProfile writer_qos(std::string_view topic) { return adaptarm::stack::recorded_qos(topic, kLockstep); }
QosProfile reader_qos(std::string_view topic) { return adaptarm::stack::loop_reader_qos(topic, kLockstep); }
// No reply this long after a state: it or its reply was lost (best-effort readers).
constexpr auto kLostReply = std::chrono::milliseconds(20);

int run_pong(Participant& participant, const Options& options) {
  auto commands = participant.create_publisher<msg::JointCommand>(writer_qos(topics::kJointCommand));
  msg::JointCommand command;
  command.tau.assign(std::size_t(options.joints), 0.0);
  SubscriberCallbacks<msg::JointState> callbacks;
  callbacks.on_data = [&](const msg::JointState& state) {
    command.seq = state.seq;
    command.state_seq = state.seq;
    command.stamp_ns = state.stamp_ns;
    (void)commands->publish(command);
  };
  auto states = participant.create_subscriber<msg::JointState>(reader_qos(topics::kJointState), callbacks);
  // The middleware thread answers in on_data. This thread ends the process cleanly (a killed Fast
  // process leaves /dev/shm files behind) once the ping has come and gone, or at --seconds.
  const auto end = Clock::now() + std::chrono::duration<double>(options.seconds);
  bool ping_seen = false;
  while (Clock::now() < end) {
    const int matched = states->matched_count();
    if (ping_seen && matched == 0) break;
    ping_seen = ping_seen || matched > 0;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return 0;
}

// The ping's one output line (parsed by bench/lockstep/run_lockstep_bench.sh), then the
// process exits at once (code 0); exit code 3 when no round trip completed.
int report(const Options& options, const char* wait, std::vector<double>& rtt_us, double elapsed,
           std::uint64_t timeouts) {
  if (rtt_us.empty()) {
    std::fprintf(stderr, "ping: no round trip completed\n");
    return 3;
  }
  std::sort(rtt_us.begin(), rtt_us.end());
  const auto percentile = [&](double p) {
    return rtt_us[std::min(rtt_us.size() - 1, std::size_t(p * double(rtt_us.size())))];
  };
  std::printf("ping=%s wait=%s round_trips=%zu rate=%.0f/s median_us=%.1f p99_us=%.1f timeouts=%llu\n",
              std::string(to_string(options.vendor)).c_str(), wait, rtt_us.size(), double(rtt_us.size()) / elapsed,
              percentile(0.5), percentile(0.99), static_cast<unsigned long long>(timeouts));
  // The measurement is over: exit without tearing the endpoints down. Fast DDS 2.9 can hang
  // deleting a writer (RTPSWriter::release_change, traced with gdb), and the lockstep bench
  // waits for this process's output to end: one hung teardown stalled the whole bench.
  std::fflush(stdout);
  std::_Exit(0);
}

int run_ping(Participant& participant, const Options& options) {
  auto states = participant.create_publisher<msg::JointState>(writer_qos(topics::kJointState));
  auto commands = participant.create_subscriber<msg::JointCommand>(reader_qos(topics::kJointCommand));
  if (!states->wait_for_matched(1, std::chrono::seconds(15)) ||
      !commands->wait_for_matched(1, std::chrono::seconds(15))) {
    std::fprintf(stderr, "ping: no pong matched within 15 s\n");
    return 2;
  }
  msg::JointState state;
  state.q.assign(std::size_t(options.joints), 0.1);
  state.qd.assign(std::size_t(options.joints), 0.2);
  state.tau.assign(std::size_t(options.joints), 0.3);
  std::uint64_t timeouts = 0;
  // One round trip: publish, then wait for the command answering this seq (stale ones skipped).
  const auto round_trip = [&](std::uint64_t seq) -> bool {
    state.seq = seq;
    state.stamp_ns = std::uint64_t(Clock::now().time_since_epoch().count());
    if (!states->publish(state).ok()) return false;
    const auto give_up = Clock::now() + kLostReply;
    while (Clock::now() < give_up) {
      if (!commands->wait_for_data(give_up - Clock::now())) continue;
      const auto reply = commands->take_latest();
      if (reply && reply->state_seq == seq) return true;
    }
    ++timeouts;
    return false;
  };
  std::uint64_t seq = 0;
  for (int i = 0; i < options.warmup; ++i) round_trip(++seq);
  timeouts = 0;
  std::vector<double> rtt_us;
  rtt_us.reserve(200000);
  const auto start = Clock::now();
  const auto end = start + std::chrono::duration<double>(options.seconds);
  while (Clock::now() < end) {
    const auto t0 = Clock::now();
    if (round_trip(++seq)) {
      rtt_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    }
  }
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  return report(options, "thread", rtt_us, elapsed, timeouts);
}

// Ping answering from its on_data callback, as the lockstep plant does: the next state is
// published from the middleware thread that delivered the reply (no hand-off to another thread).
int run_ping_callback(Participant& participant, const Options& options) {
  auto states = participant.create_publisher<msg::JointState>(writer_qos(topics::kJointState));
  msg::JointState state;
  state.q.assign(std::size_t(options.joints), 0.1);
  state.qd.assign(std::size_t(options.joints), 0.2);
  state.tau.assign(std::size_t(options.joints), 0.3);
  std::mutex mutex;
  std::condition_variable done;
  std::vector<double> rtt_us;
  rtt_us.reserve(400000);
  Clock::time_point sent_at, measure_from, end_at = Clock::time_point::max();
  bool finished = false;
  std::uint64_t seq = 0;
  const auto send_next = [&] {  // mutex held
    state.seq = ++seq;
    state.stamp_ns = std::uint64_t(Clock::now().time_since_epoch().count());
    sent_at = Clock::now();
    (void)states->publish(state);
  };
  SubscriberCallbacks<msg::JointCommand> callbacks;
  callbacks.on_data = [&](const msg::JointCommand& reply) {
    std::lock_guard<std::mutex> lock(mutex);
    if (finished || reply.state_seq != seq) return;
    const auto now = Clock::now();
    if (seq > std::uint64_t(options.warmup)) {
      if (rtt_us.empty()) measure_from = sent_at;
      rtt_us.push_back(std::chrono::duration<double, std::micro>(now - sent_at).count());
    }
    // From the first reply past the warm-up: a reply at exactly seq == warmup may never come (a
    // 1 s stall re-sends under the next seq), and the run then never ended, pinging forever.
    if (end_at == Clock::time_point::max() && seq >= std::uint64_t(options.warmup)) {
      end_at = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.seconds));
    }
    if (now >= end_at) {
      finished = true;
      done.notify_all();
      return;
    }
    send_next();
  };
  auto commands = participant.create_subscriber<msg::JointCommand>(reader_qos(topics::kJointCommand), callbacks);
  if (!states->wait_for_matched(1, std::chrono::seconds(15)) ||
      !commands->wait_for_matched(1, std::chrono::seconds(15))) {
    std::fprintf(stderr, "ping: no pong matched within 15 s\n");
    return 2;
  }
  std::unique_lock<std::mutex> lock(mutex);
  std::uint64_t timeouts = 0;
  send_next();
  while (!finished) {
    // A lost state or reply would stall the chain: the next state after kLostReply.
    const std::uint64_t before = seq;
    if (!done.wait_for(lock, kLostReply, [&] { return finished || seq != before; })) {
      ++timeouts;
      send_next();
    }
  }
  const double elapsed = std::chrono::duration<double>(Clock::now() - measure_from).count();
  lock.unlock();
  commands.reset();
  return report(options, "callback", rtt_us, elapsed, timeouts);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    register_builtin_backends();
    const Options options = parse(argc, argv);
    TransportConfig config;
    config.vendor = options.vendor;
    config.domain_id = options.domain;
    config.topic_prefix = "adaptarm_bench/";
    config.vendor_config_file = options.vendor_config;
    auto participant = make_participant(config);
    if (options.role == "pong") return run_pong(*participant, options);
    return options.wait == "callback" ? run_ping_callback(*participant, options) : run_ping(*participant, options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_pingpong: %s\n", e.what());
    return 1;
  }
}
