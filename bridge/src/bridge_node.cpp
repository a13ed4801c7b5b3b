#include "adaptarm/bridge/bridge_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <mutex>
#include <random>
#include <thread>
#include <vector>

#include "adaptarm/bridge/client_queue.hpp"
#include "adaptarm/bridge/parameter_bridge.hpp"
#include "adaptarm/bridge/protocol.hpp"
#include "adaptarm/nodes/recorder_node.hpp"
#include "adaptarm/nodes/ros2_joint_states.hpp"
#include "adaptarm/recorder/topic_schemas.hpp"
#include "ws_server.hpp"

namespace adaptarm::bridge {
namespace {

using Clock = std::chrono::steady_clock;

double steady_s() { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); }

// A client's socket may hold this much unsent data; beyond it frames wait in the client's queue,
// where the oldest are dropped.
constexpr std::size_t kMaxSocketBacklog = 1 << 20;
// Frames moved out of a queue per lock, so the DDS callbacks never wait long for it.
constexpr std::size_t kFlushBatch = 64;

std::uint64_t random_request_base() {
  std::random_device rd;
  return ((static_cast<std::uint64_t>(rd()) << 32) ^ rd()) | 1u;
}

struct TopicChannel {
  Channel channel;
  std::string suffix, type_name;
  bool ros2 = false;  // rt/joint_states: ROS 2's QoS, not the stack's
};

}  // namespace

std::string_view ros2_joint_state_idl_text();  // generated from idl/ros2_joint_state.idl

struct BridgeNode::Impl {
  BridgeNodeConfig cfg;
  transport::Participant& participant;
  std::shared_ptr<spdlog::logger> log;
  std::vector<TopicChannel> channels;  // ids 1..n

  struct Client {
    explicit Client(std::size_t capacity) : queue(capacity) {}
    ClientQueue queue;
    std::map<std::uint32_t, std::uint32_t> subscriptions;  // subscription id -> channel id
    bool flush_scheduled = false;
    std::uint64_t forwarded = 0, reported_drops = 0;
  };
  struct Route {
    ClientId client;
    std::uint32_t subscription;
  };
  struct Reader {
    std::unique_ptr<transport::RawSubscriber> subscriber;
    std::vector<Route> routes;
  };

  // Guards clients and readers' routes; DDS callbacks and the I/O thread meet here.
  std::mutex mutex;
  std::map<ClientId, Client> clients;
  std::map<std::uint32_t, Reader> readers;  // by channel id; only while subscribed
  std::vector<std::uint8_t> frame;          // encode buffer (under mutex)
  std::atomic<std::uint64_t> received{0}, forwarded{0}, dropped{0}, accepted{0};

  std::mutex param_mutex;
  ParameterBridge params;
  std::unique_ptr<transport::Publisher<msg::ParamRequest>> request_pub;
  std::unique_ptr<transport::Subscriber<msg::ParamEvent>> event_sub;

  std::unique_ptr<WsServer> server;  // last: stopped first

  Impl(BridgeNodeConfig c, transport::Participant& p)
      : cfg(std::move(c)),
        participant(p),
        log(spdlog::default_logger()->clone(cfg.name)),
        params(ParameterBridgeOptions{0.5, cfg.param_timeout_s, random_request_base()}) {
    std::uint32_t id = 1;
    for (const auto& [suffix, type] : nodes::recordable_topics()) {
      Channel ch;
      ch.id = id++;
      ch.topic = p.topic_name(suffix);
      ch.encoding = recorder::kMessageEncoding;
      ch.schema_name = recorder::schema_name_of(type);
      ch.schema = std::string(recorder::adaptarm_idl_text());
      ch.schema_encoding = recorder::kSchemaEncoding;
      channels.push_back({ch, suffix, ch.schema_name});
    }
    if (cfg.ros2_joint_states) {
      Channel ch;
      ch.id = id++;
      ch.topic = p.topic_name(ros2::kJointStatesTopic);
      ch.encoding = recorder::kMessageEncoding;
      ch.schema_name = std::string(ros2::kJointStateTypeName);
      ch.schema = std::string(ros2_joint_state_idl_text());
      ch.schema_encoding = recorder::kSchemaEncoding;
      channels.push_back({ch, std::string(ros2::kJointStatesTopic), ch.schema_name, true});
    }
    request_pub = p.create_publisher<msg::ParamRequest>(nodes::stack_qos(transport::topics::kParamRequest, cfg.stack));
    transport::SubscriberCallbacks<msg::ParamEvent> on_event;
    on_event.on_data = [this](const msg::ParamEvent& ev) {
      ParameterOutput out;
      {
        std::lock_guard<std::mutex> lock(param_mutex);
        params.on_event(ev, steady_s(), out);
      }
      dispatch(std::move(out));
    };
    event_sub = p.create_subscriber<msg::ParamEvent>(nodes::stack_qos(transport::topics::kParamEvent, cfg.stack),
                                                     std::move(on_event));
    WsServer::Handlers handlers;
    handlers.on_open = [this](ClientId client, const std::string& remote) { on_open(client, remote); };
    handlers.on_close = [this](ClientId client) { on_close(client); };
    handlers.on_text = [this](ClientId client, const std::string& text) { on_text(client, text); };
    server = std::make_unique<WsServer>(cfg.address, cfg.port, std::move(handlers));
  }

  ~Impl() {
    server->shutdown();  // no handler runs after this; posts from DDS threads are queued, never run
    event_sub.reset();
    std::map<std::uint32_t, Reader> gone;
    {
      std::lock_guard<std::mutex> lock(mutex);
      gone.swap(readers);
    }
    gone.clear();  // outside the lock: a callback in flight may be waiting for it
  }

  void dispatch(ParameterOutput out) {
    for (const msg::ParamRequest& r : out.requests) {
      if (auto s = request_pub->publish(r); !s) log->error("param_request not sent: {}", s.message());
    }
    for (auto& m : out.messages) {
      server->post([this, m = std::move(m)] { server->send_text(m.client, m.json); });
    }
  }

  // ---- I/O thread -------------------------------------------------------------------------

  void on_open(ClientId client, const std::string& remote) {
    accepted.fetch_add(1);
    log->info("client {} connected from {}", client, remote);
    {
      std::lock_guard<std::mutex> lock(mutex);
      clients.emplace(client, Client(cfg.client_queue));
    }
    const auto& t = participant.config();
    server->send_text(client, server_info_json("adaptarm bridge", {"parameters", "parametersSubscribe"},
                                               {{"dds", std::string(transport::to_string(t.vendor))},
                                                {"domain", std::to_string(t.domain_id)},
                                                {"prefix", t.topic_prefix},
                                                {"partition", t.partition},
                                                {"mode", cfg.stack.mode == transport::ClockMode::kLockstep
                                                             ? "lockstep" : "realtime"}}));
    std::vector<Channel> list;
    for (const auto& c : channels) list.push_back(c.channel);
    server->send_text(client, advertise_json(list));
  }

  void on_close(ClientId client) {
    std::vector<std::unique_ptr<transport::RawSubscriber>> unused;
    std::uint64_t sent = 0, lost = 0;
    {
      std::lock_guard<std::mutex> lock(mutex);
      const auto it = clients.find(client);
      if (it == clients.end()) return;
      sent = it->second.forwarded;
      lost = it->second.queue.dropped();
      for (const auto& [sub, channel] : it->second.subscriptions) remove_route(client, sub, channel, unused);
      clients.erase(it);
    }
    {
      std::lock_guard<std::mutex> lock(param_mutex);
      params.remove_client(client);
    }
    unused.clear();
    log->info("client {} disconnected: {} messages sent, {} dropped (queue full)", client, sent, lost);
  }

  void on_text(ClientId client, const std::string& text) {
    ClientMessage message;
    try {
      message = parse_client_message(text);
    } catch (const ProtocolError& e) {
      log->warn("client {}: {}", client, e.what());
      server->send_text(client, status_json(StatusLevel::kError, e.what()));
      return;
    }
    std::visit([&](const auto& m) { handle(client, m); }, message);
  }

  void handle(ClientId client, const Subscribe& s) {
    for (const auto& sub : s.subscriptions) {
      if (sub.channel_id == 0 || sub.channel_id > channels.size()) {
        server->send_text(client, status_json(StatusLevel::kError, "subscribe: unknown channel id " +
                                                                       std::to_string(sub.channel_id)));
        continue;
      }
      bool need_reader = false;
      {
        std::lock_guard<std::mutex> lock(mutex);
        Client& c = clients.at(client);
        if (c.subscriptions.count(sub.id) != 0) {
          server->send_text(client, status_json(StatusLevel::kError, "subscribe: subscription id " +
                                                                         std::to_string(sub.id) + " is already in use"));
          continue;
        }
        need_reader = readers.count(sub.channel_id) == 0;
      }
      // Created outside the lock: its first callback (transient-local history) takes the lock.
      std::unique_ptr<transport::RawSubscriber> created;
      if (need_reader) created = make_reader(sub.channel_id);
      std::lock_guard<std::mutex> lock(mutex);
      Reader& reader = readers[sub.channel_id];
      if (created) reader.subscriber = std::move(created);
      reader.routes.push_back({client, sub.id});
      clients.at(client).subscriptions[sub.id] = sub.channel_id;
      log->debug("client {} subscribed to {} as {}", client, channels[sub.channel_id - 1].channel.topic, sub.id);
    }
  }

  void handle(ClientId client, const Unsubscribe& u) {
    std::vector<std::unique_ptr<transport::RawSubscriber>> unused;
    {
      std::lock_guard<std::mutex> lock(mutex);
      Client& c = clients.at(client);
      for (std::uint32_t sub : u.subscription_ids) {
        const auto it = c.subscriptions.find(sub);
        if (it == c.subscriptions.end()) continue;  // the spec: ignore unknown ids
        remove_route(client, sub, it->second, unused);
        c.subscriptions.erase(it);
      }
    }
    unused.clear();  // outside the lock (see ~Impl)
  }

  void handle(ClientId client, const GetParameters& g) {
    ParameterOutput out;
    {
      std::lock_guard<std::mutex> lock(param_mutex);
      params.on_get(client, g, out);
    }
    dispatch(std::move(out));
  }
  void handle(ClientId client, const SetParameters& s) {
    ParameterOutput out;
    {
      std::lock_guard<std::mutex> lock(param_mutex);
      params.on_set(client, s, steady_s(), out);
    }
    for (const auto& item : s.parameters) {
      log->info("client {}: set {} = {} values", client, item.name, item.values.size());
    }
    dispatch(std::move(out));
  }
  void handle(ClientId client, const SubscribeParameterUpdates& s) {
    std::lock_guard<std::mutex> lock(param_mutex);
    params.subscribe(client, s.names);
  }
  void handle(ClientId client, const UnsubscribeParameterUpdates& s) {
    std::lock_guard<std::mutex> lock(param_mutex);
    params.unsubscribe(client, s.names);
  }

  // Under `mutex`. A reader nobody reads any more is handed out to be destroyed unlocked.
  void remove_route(ClientId client, std::uint32_t sub, std::uint32_t channel,
                    std::vector<std::unique_ptr<transport::RawSubscriber>>& unused) {
    const auto it = readers.find(channel);
    if (it == readers.end()) return;
    auto& routes = it->second.routes;
    routes.erase(std::remove_if(routes.begin(), routes.end(),
                                [&](const Route& r) { return r.client == client && r.subscription == sub; }),
                 routes.end());
    if (routes.empty()) {
      unused.push_back(std::move(it->second.subscriber));
      readers.erase(it);
    }
  }

  std::unique_ptr<transport::RawSubscriber> make_reader(std::uint32_t channel_id) {
    const TopicChannel& tc = channels[channel_id - 1];
    // A viewer: the loop's own QoS, volatile (one that joins mid-run sees the run from now, not
    // a history replay), best-effort. --reliable in lockstep: the recorder's QoS (transient-local
    // on the per-step topics), so every step reaches the clients even when this side of
    // discovery completed a moment after the writer's (the plant starts on the writer's match).
    // No deadline: silence is not the bridge's business.
    const bool every_step = cfg.reliable && cfg.stack.mode == transport::ClockMode::kLockstep;
    transport::QosProfile qos = tc.ros2 ? (every_step ? nodes::ros2_joint_states_qos(cfg.stack) : nodes::ros2_default_qos())
                                        : (every_step ? nodes::recorded_qos(tc.suffix, cfg.stack)
                                                      : nodes::stack_qos(tc.suffix, cfg.stack));
    qos.deadline_s.reset();
    if (!cfg.reliable) qos.reliability = transport::QosProfile::Reliability::kBestEffort;
    transport::RawCallbacks callbacks;
    callbacks.on_sample = [this, channel_id](const transport::RawSample& sample) { on_sample(channel_id, sample); };
    return participant.create_raw_subscriber(tc.suffix, tc.type_name, qos, std::move(callbacks));
  }

  // ---- DDS threads ------------------------------------------------------------------------

  void on_sample(std::uint32_t channel_id, const transport::RawSample& sample) {
    received.fetch_add(1, std::memory_order_relaxed);
    ClientId to_flush[8];
    std::size_t n_flush = 0;
    std::vector<ClientId> more;
    {
      std::lock_guard<std::mutex> lock(mutex);
      const auto reader = readers.find(channel_id);
      if (reader == readers.end()) return;
      for (const Route& route : reader->second.routes) {
        auto client = clients.find(route.client);
        if (client == clients.end()) continue;
        encode_message_data(route.subscription, static_cast<std::uint64_t>(sample.reception_timestamp_ns), sample.data,
                            sample.size, frame);
        const std::uint64_t before = client->second.queue.dropped();
        client->second.queue.push(frame);
        if (client->second.queue.dropped() != before) dropped.fetch_add(1, std::memory_order_relaxed);
        if (!client->second.flush_scheduled) {
          client->second.flush_scheduled = true;
          if (n_flush < 8) to_flush[n_flush++] = route.client; else more.push_back(route.client);
        }
      }
    }
    for (std::size_t i = 0; i < n_flush; ++i) schedule_flush(to_flush[i], std::chrono::microseconds(0));
    for (ClientId c : more) schedule_flush(c, std::chrono::microseconds(0));
  }

  void schedule_flush(ClientId client, std::chrono::microseconds delay) {
    auto fn = [this, client] { flush(client); };
    if (delay.count() == 0) server->post(std::move(fn)); else server->post_after(delay, std::move(fn));
  }

  // I/O thread: moves queued frames to the socket while its backlog is small.
  void flush(ClientId client) {
    std::vector<std::vector<std::uint8_t>> batch;
    for (;;) {
      if (server->buffered_amount(client) >= kMaxSocketBacklog) {
        schedule_flush(client, std::chrono::microseconds(2000));  // the socket drains meanwhile
        return;
      }
      {
        std::lock_guard<std::mutex> lock(mutex);
        const auto it = clients.find(client);
        if (it == clients.end()) return;
        if (it->second.queue.empty()) {
          it->second.flush_scheduled = false;
          return;
        }
        while (!it->second.queue.empty() && batch.size() < kFlushBatch) batch.push_back(it->second.queue.pop());
        it->second.forwarded += batch.size();
      }
      for (const auto& f : batch) server->send_binary(client, f.data(), f.size());
      forwarded.fetch_add(batch.size(), std::memory_order_relaxed);
      batch.clear();
    }
  }

  void report_drops() {
    std::lock_guard<std::mutex> lock(mutex);
    for (auto& [id, c] : clients) {
      if (c.queue.dropped() != c.reported_drops) {
        log->warn("client {}: {} messages dropped so far (it reads slower than the stack publishes)", id,
                  c.queue.dropped());
        c.reported_drops = c.queue.dropped();
      }
    }
  }
};

BridgeNode::BridgeNode(BridgeNodeConfig config, transport::Participant& participant)
    : impl_(std::make_unique<Impl>(std::move(config), participant)) {}
BridgeNode::~BridgeNode() = default;

std::uint16_t BridgeNode::port() const { return impl_->server->port(); }

BridgeStats BridgeNode::stats() const {
  return {impl_->accepted.load(), impl_->received.load(), impl_->forwarded.load(), impl_->dropped.load()};
}

int BridgeNode::run(const std::atomic<bool>& stop) {
  Impl& s = *impl_;
  s.log->info("Foxglove WebSocket ({}) on ws://{}:{}, {} topics, vendor {}", kSubprotocol, s.cfg.address, port(),
              s.channels.size(), transport::to_string(s.participant.vendor()));
  auto last_report = Clock::now();
  while (!stop) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // housekeeping tick, not a data wait
    ParameterOutput out;
    {
      std::lock_guard<std::mutex> lock(s.param_mutex);
      s.params.tick(steady_s(), out);
    }
    s.dispatch(std::move(out));
    if (Clock::now() - last_report > std::chrono::seconds(5)) {
      s.report_drops();
      last_report = Clock::now();
    }
  }
  const BridgeStats st = stats();
  s.log->info("stopped: {} clients, {} samples received, {} messages sent, {} dropped", st.clients, st.received,
              st.forwarded, st.dropped);
  return 0;
}

}  // namespace adaptarm::bridge
