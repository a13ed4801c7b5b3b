// In-memory backend: every participant of the process with the same domain id and partition
// shares one bus. Delivery is synchronous on the publishing thread. QoS semantics kept: DDS
// request/offered matching on reliability and durability, transient-local replay of the last
// `depth` samples (all for keep-all) to late joiners, type names must be equal to match, the
// deadline watchdog of RawSubscriber, and liveliness = number of matched writers.

#include "in_memory.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <tuple>

#include "wall_clock.hpp"

namespace adaptarm::transport::detail {
namespace {

bool offered_satisfies(const QosProfile& offered, const QosProfile& requested) {
  // Enumerators are declared weakest first, so "at least as strong" is >=.
  return offered.reliability >= requested.reliability && offered.durability >= requested.durability;
}

class InMemorySubscriber;
class InMemoryPublisher;

/// The bus's handle on a subscriber; outlives it so a delivery racing with its destruction is
/// safe (owner becomes null under `mutex`). Recursive: a callback may publish to its own topic.
struct ReaderSlot {
  std::string type_name;
  QosProfile qos;
  std::atomic<int> matched_writers{0};  // changed under the bus mutex
  std::recursive_mutex mutex;
  InMemorySubscriber* owner = nullptr;
};

struct WriterSlot {
  std::string type_name;
  QosProfile qos;
  std::atomic<int> matched_readers{0};
  std::mutex mutex;
  InMemoryPublisher* owner = nullptr;
  // Under the bus mutex:
  std::vector<std::shared_ptr<ReaderSlot>> readers;
  // Transient-local history, oldest first from retained_begin (a ring once keep-last is full,
  // so a steady writer reuses the buffers: no allocation per sample).
  std::vector<std::vector<std::uint8_t>> retained;
  std::size_t retained_begin = 0;
  // The readers one publish delivers to (outside the bus mutex); its capacity is reused.
  // Recursive: a reader's callback may publish on this writer again (synchronous delivery).
  std::recursive_mutex publish_mutex;
  int publish_depth = 0;
  std::vector<std::shared_ptr<ReaderSlot>> delivering;

  template <class F>
  void for_each_retained(F&& f) const {
    for (std::size_t i = 0; i < retained.size(); ++i) f(retained[(retained_begin + i) % retained.size()]);
  }
  void retain(const std::uint8_t* data, std::size_t size) {
    if (qos.history == QosProfile::History::kKeepLast && retained.size() >= std::size_t(qos.depth)) {
      retained[retained_begin].assign(data, data + size);  // overwrites the oldest
      retained_begin = (retained_begin + 1) % retained.size();
    } else {
      retained.emplace_back(data, data + size);
    }
  }
};

class InMemorySubscriber final : public RawSubscriber {
 public:
  InMemorySubscriber(const std::string& topic_name, const std::string& type_name,
                     const QosProfile& qos, RawCallbacks callbacks)
      : RawSubscriber(topic_name, type_name, qos, std::move(callbacks)) {}
  ~InMemorySubscriber() override;
  void attach(std::tuple<int, std::string, std::string> key, std::shared_ptr<ReaderSlot> slot) {
    key_ = std::move(key);
    slot_ = std::move(slot);
  }
  void receive(const RawSample& sample) { deliver(sample); }
  void matched_changed(int writers) {
    set_matched_count(writers);
    report_liveliness(writers, 0);
  }

 private:
  std::tuple<int, std::string, std::string> key_;
  std::shared_ptr<ReaderSlot> slot_;
};

class InMemoryPublisher final : public RawPublisher {
 public:
  InMemoryPublisher(const std::string& topic_name, const std::string& type_name)
      : RawPublisher(topic_name, type_name) {}
  ~InMemoryPublisher() override;
  void attach(std::tuple<int, std::string, std::string> key, std::shared_ptr<WriterSlot> slot) {
    key_ = std::move(key);
    slot_ = std::move(slot);
  }
  Status publish(const std::uint8_t* data, std::size_t size) override;
  // Delivery is synchronous: whatever publish() returned from has reached every reader.
  bool wait_for_acknowledgments(std::chrono::milliseconds) override { return true; }
  bool paces_to_slow_readers() const override { return true; }
  void matched_changed(int readers) { set_matched_count(readers); }

 private:
  std::tuple<int, std::string, std::string> key_;
  std::shared_ptr<WriterSlot> slot_;
};

void notify_matched(const std::shared_ptr<ReaderSlot>& slot) {
  std::lock_guard<std::recursive_mutex> lock(slot->mutex);
  if (slot->owner) slot->owner->matched_changed(slot->matched_writers.load());
}
void notify_matched(const std::shared_ptr<WriterSlot>& slot) {
  std::lock_guard<std::mutex> lock(slot->mutex);
  if (slot->owner) slot->owner->matched_changed(slot->matched_readers.load());
}
void send(const std::shared_ptr<ReaderSlot>& slot, const RawSample& sample) {
  std::lock_guard<std::recursive_mutex> lock(slot->mutex);
  if (slot->owner) slot->owner->receive(sample);
}

/// Process-wide topics keyed by (domain id, partition, full topic name).
class Bus {
 public:
  using Key = std::tuple<int, std::string, std::string>;

  static Bus& instance() {
    static Bus* bus = new Bus();  // never destroyed: endpoints may be closed during exit
    return *bus;
  }

  void add_reader(const Key& key, const std::shared_ptr<ReaderSlot>& reader) {
    std::vector<std::shared_ptr<WriterSlot>> matched;
    std::vector<std::vector<std::uint8_t>> replay;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      Topic& topic = topics_[key];
      topic.readers.push_back(reader);
      for (const auto& writer : topic.writers) {
        if (!connect(*writer, reader)) continue;
        matched.push_back(writer);
        if (reader->qos.durability == QosProfile::Durability::kTransientLocal) {
          writer->for_each_retained([&](const std::vector<std::uint8_t>& bytes) { replay.push_back(bytes); });
        }
      }
    }
    for (const auto& writer : matched) notify_matched(writer);
    if (!matched.empty()) notify_matched(reader);
    for (const auto& bytes : replay) {
      const std::int64_t now = wall_clock_ns();
      send(reader, RawSample{bytes.data(), bytes.size(), now, now});
    }
  }

  void remove_reader(const Key& key, const std::shared_ptr<ReaderSlot>& reader) {
    std::vector<std::shared_ptr<WriterSlot>> unmatched;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      Topic& topic = topics_[key];
      erase(topic.readers, reader);
      for (const auto& writer : topic.writers) {
        auto& readers = writer->readers;
        if (std::find(readers.begin(), readers.end(), reader) == readers.end()) continue;
        erase(readers, reader);
        --writer->matched_readers;
        unmatched.push_back(writer);
      }
      erase_if_unused(key);
    }
    for (const auto& writer : unmatched) notify_matched(writer);
  }

  void add_writer(const Key& key, const std::shared_ptr<WriterSlot>& writer) {
    std::vector<std::shared_ptr<ReaderSlot>> matched;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      Topic& topic = topics_[key];
      topic.writers.push_back(writer);
      for (const auto& reader : topic.readers) {
        if (connect(*writer, reader)) matched.push_back(reader);
      }
    }
    if (!matched.empty()) notify_matched(writer);
    for (const auto& reader : matched) notify_matched(reader);
  }

  void remove_writer(const Key& key, const std::shared_ptr<WriterSlot>& writer) {
    std::vector<std::shared_ptr<ReaderSlot>> unmatched;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      erase(topics_[key].writers, writer);
      for (const auto& reader : writer->readers) {
        --reader->matched_writers;
        unmatched.push_back(reader);
      }
      writer->readers.clear();
      erase_if_unused(key);
    }
    for (const auto& reader : unmatched) notify_matched(reader);
  }

  void publish(WriterSlot& writer, const std::uint8_t* data, std::size_t size) {
    const std::lock_guard<std::recursive_mutex> publishing(writer.publish_mutex);
    // A publish from inside one of this writer's deliveries gets a list of its own.
    std::vector<std::shared_ptr<ReaderSlot>> nested;
    std::vector<std::shared_ptr<ReaderSlot>>& readers = writer.publish_depth == 0 ? writer.delivering : nested;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (writer.qos.durability == QosProfile::Durability::kTransientLocal) writer.retain(data, size);
      readers = writer.readers;  // reuses its capacity
    }
    const std::int64_t now = wall_clock_ns();
    const RawSample sample{data, size, now, now};
    ++writer.publish_depth;
    for (const auto& reader : readers) send(reader, sample);
    --writer.publish_depth;
  }

 private:
  struct Topic {
    std::vector<std::shared_ptr<ReaderSlot>> readers;
    std::vector<std::shared_ptr<WriterSlot>> writers;
  };

  static bool matches(const WriterSlot& writer, const ReaderSlot& reader) {
    return writer.type_name == reader.type_name && offered_satisfies(writer.qos, reader.qos);
  }
  // Under mutex_: when they match, `writer` delivers to `reader` from now on, and each counts the other.
  static bool connect(WriterSlot& writer, const std::shared_ptr<ReaderSlot>& reader) {
    if (!matches(writer, *reader)) return false;
    writer.readers.push_back(reader);
    ++writer.matched_readers;
    ++reader->matched_writers;
    return true;
  }
  template <class T>
  static void erase(std::vector<T>& items, const T& item) {
    items.erase(std::remove(items.begin(), items.end(), item), items.end());
  }
  void erase_if_unused(const Key& key) {
    auto it = topics_.find(key);
    if (it != topics_.end() && it->second.readers.empty() && it->second.writers.empty()) {
      topics_.erase(it);
    }
  }

  std::mutex mutex_;
  std::map<Key, Topic> topics_;
};

InMemorySubscriber::~InMemorySubscriber() {
  close();
  {
    std::lock_guard<std::recursive_mutex> lock(slot_->mutex);  // waits for a delivery in progress
    slot_->owner = nullptr;
  }
  Bus::instance().remove_reader(key_, slot_);
}

InMemoryPublisher::~InMemoryPublisher() {
  {
    std::lock_guard<std::mutex> lock(slot_->mutex);
    slot_->owner = nullptr;
  }
  Bus::instance().remove_writer(key_, slot_);
}

Status InMemoryPublisher::publish(const std::uint8_t* data, std::size_t size) {
  Bus::instance().publish(*slot_, data, size);
  return Status::success();
}

class InMemoryParticipant final : public Participant {
 public:
  explicit InMemoryParticipant(const TransportConfig& config) : Participant(config) {}
  std::string guid() const override {
    return "inmemory." + std::to_string(reinterpret_cast<std::uintptr_t>(this));
  }

 protected:
  std::unique_ptr<RawSubscriber> make_raw_subscriber(const std::string& topic_name,
                                                     const std::string& type_name,
                                                     const QosProfile& qos,
                                                     RawCallbacks callbacks) override {
    auto subscriber =
        std::make_unique<InMemorySubscriber>(topic_name, type_name, qos, std::move(callbacks));
    const Bus::Key key{config().domain_id, config().partition, topic_name};
    Bus::instance().add_reader(key, attached_slot<ReaderSlot>(*subscriber, key, type_name, qos));
    return subscriber;
  }

  std::unique_ptr<RawPublisher> make_raw_publisher(const std::string& topic_name,
                                                   const std::string& type_name,
                                                   const QosProfile& qos) override {
    auto publisher = std::make_unique<InMemoryPublisher>(topic_name, type_name);
    const Bus::Key key{config().domain_id, config().partition, topic_name};
    Bus::instance().add_writer(key, attached_slot<WriterSlot>(*publisher, key, type_name, qos));
    return publisher;
  }

 private:
  // The endpoint's place on the bus: what it matches by (type, QoS) and whom the bus calls.
  template <class Slot, class Endpoint>
  static std::shared_ptr<Slot> attached_slot(Endpoint& endpoint, const Bus::Key& key, const std::string& type_name,
                                             const QosProfile& qos) {
    auto slot = std::make_shared<Slot>();
    slot->type_name = type_name;
    slot->qos = qos;
    slot->owner = &endpoint;
    endpoint.attach(key, slot);
    return slot;
  }
};

}  // namespace

std::unique_ptr<Participant> make_in_memory_participant(const TransportConfig& config) {
  return std::make_unique<InMemoryParticipant>(config);
}

}  // namespace adaptarm::transport::detail
