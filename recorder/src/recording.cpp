#include "adaptarm/recorder/recording.hpp"

#include <stdexcept>

#include "adaptarm/recorder/topic_schemas.hpp"

namespace adaptarm::recorder {

Recording::Recording(const std::string& path, RecordingOptions options)
    : Recording(std::make_unique<FileSink>(path, options.overwrite), std::move(options)) {}

Recording::Recording(std::unique_ptr<McapSink> sink, RecordingOptions options)
    : sink_(std::move(sink)), writer_(*sink_, std::move(options.writer)) {}

Recording::~Recording() { close(); }

void Recording::add_topic(const std::string& topic, const std::string& type_name,
                          const std::string& schema_text, const KeyValueMap& channel_metadata) {
  if (topic.empty()) throw std::invalid_argument("Recording::add_topic: empty topic");
  if (type_name.empty()) {
    throw std::invalid_argument("Recording::add_topic('" + topic + "'): empty type name");
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (topic_index_.count(topic) != 0) {
    throw std::invalid_argument("Recording::add_topic: topic '" + topic + "' already registered");
  }
  auto schema = schema_ids_.find(type_name);
  if (schema == schema_ids_.end()) {
    const uint16_t id = writer_.add_schema(schema_name_of(type_name), kSchemaEncoding,
                                           std::vector<uint8_t>(schema_text.begin(), schema_text.end()));
    schema = schema_ids_.emplace(type_name, id).first;
  }
  Topic entry;
  entry.stats.topic = topic;
  entry.stats.type_name = type_name;
  entry.channel_id = writer_.add_channel(topic, schema->second, kMessageEncoding, channel_metadata);
  topic_index_.emplace(topic, topics_.size());
  topics_.push_back(std::move(entry));
}

Status Recording::add_attachment(const std::string& name, const std::string& media_type,
                                 const std::vector<uint8_t>& data, uint64_t time_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  Status status = writer_.add_attachment(name, media_type, data, time_ns, time_ns);
  if (!status && first_error_.empty()) first_error_ = status.message();
  return status;
}

Status Recording::add_metadata(const std::string& name, const KeyValueMap& metadata) {
  std::lock_guard<std::mutex> lock(mutex_);
  Status status = writer_.add_metadata(name, metadata);
  if (!status && first_error_.empty()) first_error_ = status.message();
  return status;
}

Status Recording::note_failure(Status status) {
  ++dropped_;
  if (first_error_.empty()) first_error_ = status.message();
  return status;
}

Status Recording::on_message(const std::string& topic, uint64_t sequence, uint64_t receive_time_ns,
                             uint64_t publish_time_ns, const uint8_t* data, size_t size) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto found = topic_index_.find(topic);
  if (found == topic_index_.end()) {
    return note_failure(Status::error("message on unregistered topic '" + topic + "'"));
  }
  Topic& entry = topics_[found->second];
  Status status = writer_.write(entry.channel_id, static_cast<uint32_t>(sequence), receive_time_ns,
                                publish_time_ns, data, size);
  if (!status) return note_failure(std::move(status));
  entry.gaps.add(sequence);
  ++entry.stats.count;
  entry.stats.bytes += size;
  return status;
}

Status Recording::close_chunk_if_older(uint64_t now_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  return writer_.close_chunk_if_older(now_ns);
}

RecordingStats Recording::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  RecordingStats stats;
  for (const Topic& entry : topics_) {
    TopicStats topic = entry.stats;
    topic.missing = entry.gaps.missing();
    topic.reordered = entry.gaps.reordered();
    stats.topics.push_back(std::move(topic));
  }
  stats.file_bytes = writer_.bytes_written();
  stats.chunks = writer_.chunk_count();
  stats.dropped = dropped_;
  stats.first_error = first_error_;
  return stats;
}

Status Recording::close() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (closed_) return close_status_;
  closed_ = true;
  KeyValueMap summary;
  uint64_t missing = 0;
  uint64_t reordered = 0;
  for (const Topic& entry : topics_) {
    const std::string& topic = entry.stats.topic;
    summary[topic + ".received"] = std::to_string(entry.stats.count);
    summary[topic + ".missing"] = std::to_string(entry.gaps.missing());
    summary[topic + ".reordered"] = std::to_string(entry.gaps.reordered());
    summary[topic + ".bytes"] = std::to_string(entry.stats.bytes);
    missing += entry.gaps.missing();
    reordered += entry.gaps.reordered();
  }
  summary["total.missing"] = std::to_string(missing);
  summary["total.reordered"] = std::to_string(reordered);
  summary["total.dropped"] = std::to_string(dropped_);
  Status metadata_status = writer_.add_metadata(kRecordingMetadataName, summary);
  close_status_ = writer_.close();
  if (close_status_ && !metadata_status) close_status_ = metadata_status;
  return close_status_;
}

}  // namespace adaptarm::recorder
