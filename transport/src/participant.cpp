#include "adaptarm/transport/participant.hpp"

#include <array>
#include <charconv>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>

#include "adaptarm/transport/backend_registry.hpp"
#include "deadline_watchdog.hpp"
#include "in_memory.hpp"

namespace adaptarm::transport {
namespace {

constexpr std::array<Vendor, 3> kAllVendors = {Vendor::kInMemory, Vendor::kFastDds,
                                               Vendor::kCycloneDds};

struct Registry {
  std::mutex mutex;
  std::array<ParticipantFactory, 3> factories{};  // indexed by Vendor
};

Registry& registry() {
  static Registry* instance = [] {
    auto* r = new Registry();  // never destroyed: factories may be looked up during exit
    r->factories[static_cast<std::size_t>(Vendor::kInMemory)] = &detail::make_in_memory_participant;
    return r;
  }();
  return *instance;
}

ParticipantFactory factory_of(Vendor vendor) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  return r.factories[static_cast<std::size_t>(vendor)];
}

}  // namespace

// ---- vendors and registry ----------------------------------------------------------------

Vendor vendor_from_string(std::string_view name) {
  if (name == "inmemory" || name == "memory") return Vendor::kInMemory;
  if (name == "fastdds" || name == "fast") return Vendor::kFastDds;
  if (name == "cyclonedds" || name == "cyclone") return Vendor::kCycloneDds;
  throw std::invalid_argument("DDS vendor: expected 'inmemory', 'fastdds' or 'cyclonedds', got '" +
                              std::string(name) + "'");
}

std::string_view to_string(Vendor vendor) {
  switch (vendor) {
    case Vendor::kInMemory: return "inmemory";
    case Vendor::kFastDds: return "fastdds";
    case Vendor::kCycloneDds: return "cyclonedds";
  }
  return "unknown";
}

void register_backend(Vendor vendor, ParticipantFactory factory) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.factories[static_cast<std::size_t>(vendor)] = factory;
}

std::vector<Vendor> available_vendors() {
  std::vector<Vendor> vendors;
  for (Vendor vendor : kAllVendors) {
    if (factory_of(vendor) != nullptr) vendors.push_back(vendor);
  }
  return vendors;
}

Vendor default_vendor() {
  if (const char* env = std::getenv("ADAPTARM_DDS"); env != nullptr && *env != '\0') {
    return vendor_from_string(env);
  }
  for (Vendor vendor : {Vendor::kFastDds, Vendor::kCycloneDds}) {
    if (factory_of(vendor) != nullptr) return vendor;
  }
  return Vendor::kInMemory;
}

std::optional<int> environment_domain_id() {
  const char* env = std::getenv("ADAPTARM_DOMAIN_ID");
  if (env == nullptr || *env == '\0') return std::nullopt;
  const std::string_view text(env);
  int domain = -1;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), domain);
  if (error != std::errc() || end != text.data() + text.size() || domain < 0 || domain > 232) {
    throw std::invalid_argument("ADAPTARM_DOMAIN_ID='" + std::string(text) +
                                "': not a DDS domain id (an integer in 0..232)");
  }
  return domain;
}

PortRange domain_ports(int domain) { return {7400 + 250 * domain, 7400 + 250 * domain + 249}; }

std::optional<PortRange> ephemeral_ports() {
  std::ifstream file("/proc/sys/net/ipv4/ip_local_port_range");
  PortRange range;
  if (!(file >> range.low >> range.high) || range.low > range.high) return std::nullopt;
  return range;
}

std::optional<std::string> ephemeral_port_warning(int domain, PortRange ephemeral) {
  const PortRange ports = domain_ports(domain);
  if (ports.high < ephemeral.low || ports.low > ephemeral.high) return std::nullopt;
  return "DDS domain " + std::to_string(domain) + ": its UDP ports " + std::to_string(ports.low) + "-" +
         std::to_string(ports.high) + " lie in this host's ephemeral range " + std::to_string(ephemeral.low) + "-" +
         std::to_string(ephemeral.high) +
         " (net.ipv4.ip_local_port_range), where another socket may already hold one; choose a domain whose "
         "ports lie outside it (0-100 or 215-232 with Linux's default range) or reserve them "
         "(net.ipv4.ip_local_reserved_ports)";
}

std::unique_ptr<Participant> make_participant(const TransportConfig& config) {
  const ParticipantFactory factory = factory_of(config.vendor);
  if (factory == nullptr) {
    throw std::invalid_argument("TransportConfig.vendor: backend '" +
                                std::string(to_string(config.vendor)) +
                                "' is not available (not built, or register_builtin_backends() "
                                "not called)");
  }
  if (config.domain_id < 0 || config.domain_id > 232) {
    throw std::invalid_argument("TransportConfig.domain_id: must be in 0..232, got " +
                                std::to_string(config.domain_id));
  }
  return factory(config);
}

// ---- Participant -------------------------------------------------------------------------

Participant::~Participant() = default;

namespace {
void validate_endpoint(const std::string& type_name, const QosProfile& qos) {
  validate_qos(qos);
  if (!cdr_max_encoded_size(type_name)) {
    throw std::invalid_argument("type_name: '" + type_name + "' is not an adaptarm topic type");
  }
}
}  // namespace

std::unique_ptr<RawSubscriber> Participant::create_raw_subscriber(std::string topic_suffix,
                                                                  std::string type_name,
                                                                  const QosProfile& qos,
                                                                  RawCallbacks callbacks) {
  validate_endpoint(type_name, qos);
  return make_raw_subscriber(topic_name(topic_suffix), type_name, reader_qos(qos), std::move(callbacks));
}

std::unique_ptr<RawPublisher> Participant::create_raw_publisher(std::string topic_suffix,
                                                                std::string type_name,
                                                                const QosProfile& qos) {
  validate_endpoint(type_name, qos);
  return make_raw_publisher(topic_name(topic_suffix), type_name, qos);
}

// ---- MatchedCount ------------------------------------------------------------------------

int detail::MatchedCount::get() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return count_;
}

bool detail::MatchedCount::wait_for(int count, std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  return changed_.wait_for(lock, timeout, [&] { return count_ >= count; });
}

void detail::MatchedCount::set(int count) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    count_ = count;
  }
  changed_.notify_all();
}

// ---- RawPublisher ------------------------------------------------------------------------

RawPublisher::RawPublisher(std::string topic_name, std::string type_name)
    : topic_name_(std::move(topic_name)), type_name_(std::move(type_name)) {}

RawPublisher::~RawPublisher() = default;

int RawPublisher::matched_count() const { return matched_.get(); }

bool RawPublisher::wait_for_matched(int count, std::chrono::milliseconds timeout) const {
  return matched_.wait_for(count, timeout);
}

void RawPublisher::set_matched_count(int count) { matched_.set(count); }

// ---- RawSubscriber -----------------------------------------------------------------------

RawSubscriber::RawSubscriber(std::string topic_name, std::string type_name, const QosProfile& qos,
                             RawCallbacks callbacks)
    : topic_name_(std::move(topic_name)),
      type_name_(std::move(type_name)),
      callbacks_(std::move(callbacks)) {
  if (qos.deadline_s) {
    watchdog_ = std::make_unique<detail::DeadlineWatchdog>(
        std::chrono::nanoseconds(static_cast<std::int64_t>(*qos.deadline_s * 1e9)),
        [this] { report_deadline_missed(); });
  }
}

RawSubscriber::~RawSubscriber() {
  close();
  watchdog_.reset();
}

void RawSubscriber::close() {
  std::lock_guard<std::recursive_mutex> lock(callback_mutex_);
  closed_ = true;
}

void RawSubscriber::deliver(const RawSample& sample) {
  if (watchdog_) watchdog_->feed();
  std::lock_guard<std::recursive_mutex> lock(callback_mutex_);
  if (!closed_ && callbacks_.on_sample) callbacks_.on_sample(sample);
}

void RawSubscriber::report_deadline_missed() {
  std::lock_guard<std::recursive_mutex> lock(callback_mutex_);
  if (closed_) return;
  ++deadline_missed_;
  if (callbacks_.on_deadline_missed) callbacks_.on_deadline_missed(deadline_missed_);
}

std::uint64_t RawSubscriber::deadline_missed_count() const {
  std::lock_guard<std::recursive_mutex> lock(callback_mutex_);
  return deadline_missed_;
}

void RawSubscriber::set_matched_count(int count) {
  matched_.set(count);
  std::lock_guard<std::recursive_mutex> lock(callback_mutex_);
  if (!closed_ && callbacks_.on_matched_changed) callbacks_.on_matched_changed(count);
}

void RawSubscriber::report_liveliness(int alive_writers, int not_alive_writers) {
  std::lock_guard<std::recursive_mutex> lock(callback_mutex_);
  if (!closed_ && callbacks_.on_liveliness_changed) {
    callbacks_.on_liveliness_changed(alive_writers, not_alive_writers);
  }
}

int RawSubscriber::matched_count() const { return matched_.get(); }

bool RawSubscriber::wait_for_matched(int count, std::chrono::milliseconds timeout) const {
  return matched_.wait_for(count, timeout);
}

}  // namespace adaptarm::transport
