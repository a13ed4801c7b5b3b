// `adaptarm bridge` and a client that reads slower than the stack publishes (README): the client
// loses its oldest messages (counted in the bridge's log), the stack never waits for it. The
// client is this test over a raw socket with a 4 KiB receive buffer that stops reading once it
// has subscribed; a 10 s lockstep run (plant, controller, recorder, bridge with --reliable
// readers and a 10-message client queue) must then run to its end exactly as `sim` (every state
// recorded, bit for bit), the bridge count drops for that client, and once the client reads again
// what it gets ends with the run's last state: the newest messages were kept.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <regex>
#include <thread>

#include <nlohmann/json.hpp>

#include "adaptarm/transport/cdr.hpp"
#include "stack_harness.hpp"

namespace adaptarm::testing {
namespace {

using namespace std::chrono_literals;

/// A minimal WebSocket client (RFC 6455) for the Foxglove subprotocol: text frames out (masked),
/// text and binary frames in, no fragmentation (the bridge sends whole frames).
class RawWsClient {
 public:
  RawWsClient(int port, int receive_buffer) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    // Before connect, so the window the bridge sees is this small from the first byte.
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &receive_buffer, sizeof receive_buffer);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) throw std::runtime_error("connect failed");
    const std::string request = "GET / HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
                                "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
                                "Sec-WebSocket-Version: 13\r\nSec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n";
    send_all(request.data(), request.size());
    std::string response;
    while (response.find("\r\n\r\n") == std::string::npos) response += read_bytes(1);
    if (response.find(" 101 ") == std::string::npos) throw std::runtime_error("handshake refused: " + response);
  }
  ~RawWsClient() { ::close(fd_); }

  void send_text(const std::string& text) {
    std::vector<std::uint8_t> f{0x81};
    const std::uint8_t mask[4] = {1, 2, 3, 4};
    if (text.size() < 126) {
      f.push_back(static_cast<std::uint8_t>(0x80 | text.size()));
    } else {
      f.push_back(0x80 | 126);
      f.push_back(static_cast<std::uint8_t>(text.size() >> 8));
      f.push_back(static_cast<std::uint8_t>(text.size() & 0xff));
    }
    f.insert(f.end(), mask, mask + 4);
    for (std::size_t i = 0; i < text.size(); ++i) f.push_back(static_cast<std::uint8_t>(text[i]) ^ mask[i % 4]);
    send_all(f.data(), f.size());
  }

  /// The next frame: opcode and payload. Throws after `timeout` without one.
  std::pair<int, std::string> read_frame(std::chrono::milliseconds timeout = 30000ms) {
    const std::string head = read_bytes(2, timeout);
    const int opcode = head[0] & 0x0f;
    std::uint64_t length = static_cast<std::uint8_t>(head[1]) & 0x7f;
    if (length == 126 || length == 127) {
      const std::string ext = read_bytes(length == 126 ? 2 : 8, timeout);
      length = 0;
      for (char c : ext) length = length << 8 | static_cast<std::uint8_t>(c);
    }
    return {opcode, read_bytes(length, timeout)};
  }

 private:
  void send_all(const void* data, std::size_t size) {
    const char* p = static_cast<const char*>(data);
    while (size > 0) {
      const ssize_t n = ::send(fd_, p, size, MSG_NOSIGNAL);
      if (n <= 0) throw std::runtime_error("send failed");
      p += n;
      size -= static_cast<std::size_t>(n);
    }
  }
  std::string read_bytes(std::size_t size, std::chrono::milliseconds timeout = 30000ms) {
    std::string out;
    while (out.size() < size) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) throw std::runtime_error("no data from the bridge");
      char buf[65536];
      const ssize_t n = ::recv(fd_, buf, std::min(sizeof buf, size - out.size()), 0);
      if (n <= 0) throw std::runtime_error("the bridge closed the connection");
      out.append(buf, static_cast<std::size_t>(n));
    }
    return out;
  }
  int fd_ = -1;
};

/// The port of `adaptarm bridge --port 0` from its log ("ws://127.0.0.1:PORT"), bounded.
int bridge_port(const std::string& log) {
  const std::regex listening(R"(ws://127\.0\.0\.1:(\d+))");
  for (int i = 0; i < 3000; ++i) {
    std::smatch m;
    const std::string text = read_file(log);
    if (std::regex_search(text, m, listening)) return std::stoi(m[1].str());
    std::this_thread::sleep_for(10ms);  // polling the log for the line (the condition), bounded at 30 s
  }
  return -1;
}

TEST(BridgePromises, ASlowClientLosesItsOldestMessagesAndTheStackNeverWaits) {
  constexpr int kDomain = 68;
  constexpr double kDuration = 10.0;
  TempDir dir;
  std::ofstream(dir.file("scenario.yaml")) << "name: slow_client\nduration: " << kDuration
                                           << "\ninitial: { q: [0.1, -0.1], qd: [0.0, 0.0] }\n"
                                              "trajectory: { type: sine, amplitude: 0.5, omega: 1.0 }\n";
  const std::string run = dir.file("run.yaml");
  std::ofstream(run) << "robot: " << config_dir() << "/robots/two_link_paper.yaml\ncontroller: " << config_dir()
                     << "/controllers/rbf_smc.yaml\nscenario: " << dir.file("scenario.yaml") << "\n";
  auto bridge = std::make_unique<Child>(
      cyclone_process("bridge", run, kDomain, {"--port", "0", "--client-queue", "10", "--reliable", "--log-level", "info"}),
      std::map<std::string, std::string>{}, dir.file("bridge.log"));
  const int port = bridge_port(dir.file("bridge.log"));
  ASSERT_GT(port, 0) << read_file(dir.file("bridge.log"));

  RawWsClient client(port, 4096);
  int state_channel = -1;
  std::vector<int> channels;
  while (state_channel < 0) {
    const auto [opcode, text] = client.read_frame();
    if (opcode != 1) continue;
    const auto j = nlohmann::json::parse(text);
    if (j.value("op", "") != "advertise") continue;
    for (const auto& c : j["channels"]) {
      channels.push_back(c["id"].get<int>());
      if (c["topic"] == "adaptarm/joint_state") state_channel = c["id"].get<int>();
    }
  }
  nlohmann::json subscribe{{"op", "subscribe"}, {"subscriptions", nlohmann::json::array()}};
  for (std::size_t i = 0; i < channels.size(); ++i) {
    subscribe["subscriptions"].push_back({{"id", static_cast<int>(i) + 1}, {"channelId", channels[i]}});
  }
  client.send_text(subscribe.dump());
  int state_subscription = 0;
  for (std::size_t i = 0; i < channels.size(); ++i) {
    if (channels[i] == state_channel) state_subscription = static_cast<int>(i) + 1;
  }
  // From here the client reads nothing until the run is over.

  auto recorder = std::make_unique<Child>(cyclone_process("record", run, kDomain, {"-o", dir.file("run.mcap"), "--mode", "lockstep"}),
                                          std::map<std::string, std::string>{}, dir.file("recorder.log"));
  auto controller = std::make_unique<Child>(
      cyclone_process("controller", run, kDomain, {"--mode", "lockstep", "--wait-for-readers", "3"}),
      std::map<std::string, std::string>{}, dir.file("controller.log"));
  // joint_state readers: controller, recorder, bridge (its client subscribed)
  auto plant = std::make_unique<Child>(
      cyclone_process("plant", run, kDomain,
                      {"--mode", "lockstep", "--wait-for-readers", "3", "--wait-for-truth-readers", "2", "--stats",
                       dir.file("plant.json")}),
      std::map<std::string, std::string>{}, dir.file("plant.log"));
  auto logs = [&] {
    return read_file(dir.file("plant.log")) + read_file(dir.file("bridge.log")) + read_file(dir.file("recorder.log"));
  };
  ASSERT_EQ(plant->wait(150), 0) << logs();
  EXPECT_EQ(controller->wait(30), 0) << logs();
  ASSERT_EQ(recorder->wait(30), 0) << logs();
  // The stack ran its whole run as `sim` does, the stalled client notwithstanding.
  const SimComparison c = compare_with_sim(run, dir.file("run.mcap"), kDuration);
  EXPECT_TRUE(c.equal()) << c.summary();
  EXPECT_EQ(json_int(read_file(dir.file("plant.json")), "commands_applied"), 10000) << read_file(dir.file("plant.json"));
  // The drops are proven by what the client reads below (fewer states than the run's 10 001),
  // not by the bridge's drop warning: that line is written by a periodic report, so a run shorter
  // than its period (seen in CI: 3 s) has none.
  // Reading again: what is left ends with the run's last state (the oldest were dropped).
  std::uint64_t last_seq = 0, states = 0;
  while (last_seq < 10000) {
    const auto [opcode, payload] = client.read_frame(20000ms);
    if (opcode != 2 || payload.size() < 13 || payload[0] != 0x01) continue;  // 0x01: message data
    std::uint32_t subscription = 0;
    std::memcpy(&subscription, payload.data() + 1, 4);
    if (static_cast<int>(subscription) != state_subscription) continue;
    msg::JointState s;
    const auto bytes = reinterpret_cast<const std::uint8_t*>(payload.data()) + 13;
    ASSERT_TRUE(transport::cdr_decode(bytes, payload.size() - 13, s));
    EXPECT_GE(s.seq, last_seq);
    last_seq = s.seq;
    ++states;
  }
  EXPECT_LT(states, 10001u) << "every state reached the stalled client: nothing was dropped";
  bridge->signal(SIGTERM);
  EXPECT_EQ(bridge->wait(20), 0) << read_file(dir.file("bridge.log"));
}

}  // namespace
}  // namespace adaptarm::testing
