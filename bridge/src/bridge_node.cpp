#include "adaptarm/bridge/bridge_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <mutex>
#include <random>
#include <thread>
#include <vector>

#include "adaptarm/bridge/client_queue.hpp"
#include "adaptarm/bridge/parameter_bridge.hpp"
#include "adaptarm/bridge/protocol.hpp"
#include "adaptarm/frames/frame_messages.hpp"
#include "adaptarm/frames/robot_frames.hpp"
#include "adaptarm/stack/stack_qos.hpp"
#include "adaptarm/transport/cdr.hpp"
#include "adaptarm/transport/ros2_joint_state.hpp"
#include "adaptarm/recorder/topic_schemas.hpp"
#include "ws_server.hpp"

namespace adaptarm::bridge {
namespace {

using Clock = std::chrono::steady_clock;

double steady_s() { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); }
// The clock of DDS reception timestamps (the message frames' time).
std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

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
  enum class Source {
    kTopic,        // a stack topic, passed through
    kRos2,         // rt/joint_states: ROS 2's QoS, not the stack's
    kFrames,       // tf: computed from each joint_state
    kDescription,  // robot_description: one message per subscription, no DDS reader
  };
  Channel channel;
  std::string suffix, type_name;  // the DDS topic read (tf: joint_state)
  Source source = Source::kTopic;
};

// The live page's files by URL path ("/" is index.html); read once at start.
struct WebFile {
  std::string content_type, body;
};
std::map<std::string, WebFile> load_web_root(const std::string& dir) {
  std::map<std::string, WebFile> files;
  if (dir.empty()) return files;
  const std::map<std::string, std::string> types{{".html", "text/html; charset=utf-8"},
                                                 {".js", "text/javascript; charset=utf-8"},
                                                 {".css", "text/css; charset=utf-8"},
                                                 {".png", "image/png"}};
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const auto type = types.find(entry.path().extension().string());
    if (!entry.is_regular_file() || type == types.end()) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    std::ostringstream body;
    body << in.rdbuf();
    files["/" + entry.path().filename().string()] = {type->second, body.str()};
  }
  if (const auto index = files.find("/index.html"); index != files.end()) files["/"] = index->second;
  return files;
}

}  // namespace

std::string_view ros2_joint_state_idl_text();  // generated from idl/ros2_joint_state.idl

struct BridgeNode::Impl {
  BridgeNodeConfig cfg;
  transport::Participant& participant;
  std::shared_ptr<spdlog::logger> log;
  std::vector<TopicChannel> channels;  // ids 1..n
  std::map<std::string, WebFile> web_files;
  std::vector<std::uint8_t> description_payload;  // robot_description's one message
  // tf: the joint_state decoded and the transforms encoded (one reader thread at a time).
  std::mutex frames_mutex;
  msg::JointState frames_state;
  Eigen::VectorXd frames_q;
  std::vector<frames::FrameTransform> frames_transforms;
  std::vector<std::uint8_t> frames_payload;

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
    // Every channel is CDR with an OMG IDL schema text, as the recorder writes them.
    const auto channel = [&](std::string_view suffix, std::string schema_name, std::string_view schema) {
      Channel ch;
      ch.id = id++;
      ch.topic = p.topic_name(suffix);
      ch.encoding = recorder::kMessageEncoding;
      ch.schema_name = std::move(schema_name);
      ch.schema = std::string(schema);
      ch.schema_encoding = recorder::kSchemaEncoding;
      return ch;
    };
    for (const auto& [suffix, type] : stack::recordable_topics()) {
      const Channel ch = channel(suffix, recorder::schema_name_of(type), recorder::adaptarm_idl_text());
      channels.push_back({ch, suffix, ch.schema_name});
    }
    if (cfg.ros2_joint_states) {
      const Channel ch = channel(ros2::kJointStatesTopic, std::string(ros2::kJointStateTypeName), ros2_joint_state_idl_text());
      channels.push_back({ch, std::string(ros2::kJointStatesTopic), ch.schema_name, TopicChannel::Source::kRos2});
    }
    if (cfg.frames) {
      const Channel tf = channel(frames::kFrameTransformsTopic, frames::kFrameTransformsSchemaName, frames::frame_transforms_idl());
      channels.push_back({tf, std::string(transport::topics::kJointState), "adaptarm::msg::JointState", TopicChannel::Source::kFrames});
      const Channel description =
          channel(frames::kRobotDescriptionTopic, frames::kRobotDescriptionSchemaName, frames::robot_description_idl());
      channels.push_back({description, "", "", TopicChannel::Source::kDescription});
      frames::encode_robot_description(cfg.frames->robot_description(), description_payload);
      frames_q = Eigen::VectorXd::Zero(cfg.frames->dof());
    }
    web_files = load_web_root(cfg.web_root);
    request_pub = p.create_publisher<msg::ParamRequest>(stack::stack_qos(transport::topics::kParamRequest, cfg.stack));
    transport::SubscriberCallbacks<msg::ParamEvent> on_event;
    on_event.on_data = [this](const msg::ParamEvent& ev) {
      ParameterOutput out;
      {
        std::lock_guard<std::mutex> lock(param_mutex);
        params.on_event(ev, steady_s(), out);
      }
      dispatch(std::move(out));
    };
    event_sub = p.create_subscriber<msg::ParamEvent>(stack::stack_qos(transport::topics::kParamEvent, cfg.stack),
                                                     std::move(on_event));
    WsServer::Handlers handlers;
    handlers.on_open = [this](ClientId client, const std::string& remote) { on_open(client, remote); };
    handlers.on_close = [this](ClientId client) { on_close(client); };
    handlers.on_text = [this](ClientId client, const std::string& text) { on_text(client, text); };
    handlers.on_http = [this](const std::string& resource) { return on_http(resource); };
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
    std::vector<std::string> capabilities{"parameters", "parametersSubscribe"};
    if (cfg.frames) capabilities.push_back("assets");
    server->send_text(client, server_info_json("adaptarm bridge", capabilities,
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
      const bool description = channels[sub.channel_id - 1].source == TopicChannel::Source::kDescription;
      {
        std::lock_guard<std::mutex> lock(mutex);
        Client& c = clients.at(client);
        if (c.subscriptions.count(sub.id) != 0) {
          server->send_text(client, status_json(StatusLevel::kError, "subscribe: subscription id " +
                                                                         std::to_string(sub.id) + " is already in use"));
          continue;
        }
        if (description) {  // latched: the description now, once
          c.subscriptions[sub.id] = sub.channel_id;
          encode_message_data(sub.id, static_cast<std::uint64_t>(wall_ns()), description_payload.data(),
                              description_payload.size(), frame);
          c.queue.push(frame);
          if (!c.flush_scheduled) {
            c.flush_scheduled = true;
            schedule_flush(client, std::chrono::microseconds(0));
          }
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
  // Only the meshes the description names, and only those it can find: anything else is refused
  // with the reason, so a client can show which it cannot load.
  void handle(ClientId client, const FetchAsset& f) {
    std::string error;
    std::vector<std::uint8_t> data;
    const auto& meshes = cfg.frames ? cfg.frames->mesh_uris() : std::vector<std::string>{};
    if (std::find(meshes.begin(), meshes.end(), f.uri) == meshes.end()) {
      error = f.uri + ": not a mesh of the robot description (this bridge serves only those)";
    } else if (const std::string path = frames::mesh_path(f.uri, cfg.urdf_dir, error); !path.empty()) {
      std::ifstream in(path, std::ios::binary);
      if (!in) error = f.uri + ": cannot read " + path;
      data.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    if (!error.empty()) log->warn("client {}: fetchAsset {}", client, error);
    const std::vector<std::uint8_t> response = fetch_asset_response(f.request_id, error, data);
    server->send_binary(client, response.data(), response.size());
  }

  WsServer::HttpResponse on_http(const std::string& resource) {
    const std::string path = resource.substr(0, resource.find('?'));
    if (path == "/parameters.json") {
      std::lock_guard<std::mutex> lock(param_mutex);
      return {200, "application/json", parameters_with_units_json(params.all())};
    }
    if (const auto it = web_files.find(path); it != web_files.end()) return {200, it->second.content_type, it->second.body};
    if (web_files.empty()) {
      return {404, "text/plain; charset=utf-8",
              "adaptarm bridge: the live page is not installed (share/adaptarm/web, or --web-root DIR); "
              "the Foxglove WebSocket protocol is served here\n"};
    }
    return {404, "text/plain; charset=utf-8", "adaptarm bridge: no " + path + " here\n"};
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
    const bool ros2 = tc.source == TopicChannel::Source::kRos2;
    // A viewer: the loop's own QoS, volatile (one that joins mid-run sees the run from now, not
    // a history replay), best-effort. --reliable in lockstep: the recorder's QoS (transient-local
    // on the per-step topics), so every step reaches the clients even when this side of
    // discovery completed a moment after the writer's (the plant starts on the writer's match).
    // No deadline: silence is not the bridge's business.
    const bool every_step = cfg.reliable && cfg.stack.mode == transport::ClockMode::kLockstep;
    transport::QosProfile qos = ros2 ? (every_step ? stack::ros2_joint_states_qos(cfg.stack) : stack::ros2_default_qos())
                                        : (every_step ? stack::recorded_qos(tc.suffix, cfg.stack)
                                                      : stack::stack_qos(tc.suffix, cfg.stack));
    qos.deadline_s.reset();
    if (!cfg.reliable) qos.reliability = transport::QosProfile::Reliability::kBestEffort;
    transport::RawCallbacks callbacks;
    if (tc.source == TopicChannel::Source::kFrames) {
      callbacks.on_sample = [this, channel_id](const transport::RawSample& sample) { on_state_for_frames(channel_id, sample); };
    } else {
      callbacks.on_sample = [this, channel_id](const transport::RawSample& sample) {
        on_payload(channel_id, sample.data, sample.size, sample.reception_timestamp_ns);
      };
    }
    return participant.create_raw_subscriber(tc.suffix, tc.type_name, qos, std::move(callbacks));
  }

  // ---- DDS threads ------------------------------------------------------------------------

  // tf: the transforms at this state's q, stamped with its stack time like the state.
  void on_state_for_frames(std::uint32_t channel_id, const transport::RawSample& sample) {
    std::lock_guard<std::mutex> lock(frames_mutex);
    if (!transport::cdr_decode(sample.data, sample.size, frames_state) ||
        static_cast<int>(frames_state.q.size()) != cfg.frames->dof()) {
      return;  // not this arm's state: nothing to show
    }
    for (int i = 0; i < frames_q.size(); ++i) frames_q[i] = frames_state.q[static_cast<std::size_t>(i)];
    cfg.frames->transforms(frames_q, frames_transforms);
    frames::encode_frame_transforms(static_cast<std::uint64_t>(frames_state.stamp_ns), frames_transforms, frames_payload);
    on_payload(channel_id, frames_payload.data(), frames_payload.size(), sample.reception_timestamp_ns);
  }

  void on_payload(std::uint32_t channel_id, const std::uint8_t* data, std::size_t size, std::int64_t reception_ns) {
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
        encode_message_data(route.subscription, static_cast<std::uint64_t>(reception_ns), data, size, frame);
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
