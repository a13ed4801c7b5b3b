#pragma once
// Vendor-neutral QoS profile and the per-topic defaults of SPEC §4.

#include <optional>
#include <string_view>

namespace adaptarm::transport {

/// How the stack's clock runs: lockstep (simulated time, every sample must arrive) or realtime
/// (CLOCK_MONOTONIC; a late joint state is worthless, the next one replaces it).
enum class ClockMode { kLockstep, kRealtime };

/// The QoS policies adaptarm uses, mapped to each vendor's equivalents by the backends.
/// Compatibility follows DDS request/offered rules: a reliable reader does not match a
/// best-effort writer, a transient-local reader does not match a volatile writer.
struct QosProfile {
  enum class Reliability { kBestEffort, kReliable };
  enum class Durability { kVolatile, kTransientLocal };
  enum class History { kKeepLast, kKeepAll };
  enum class Liveliness { kAutomatic, kManualByParticipant, kManualByTopic };

  Reliability reliability = Reliability::kReliable;
  Durability durability = Durability::kVolatile;
  History history = History::kKeepLast;
  /// Keep-last depth (writer history, late-joiner replay, subscriber queue). Ignored for keep-all.
  int depth = 1;
  /// Reader side: report a missed deadline when no sample arrived for this long (then once per
  /// period while the silence lasts). Every backend implements it with one steady-clock watchdog,
  /// not the DDS DEADLINE policy: see docs/dds-interop.md ("Deadline").
  std::optional<double> deadline_s;
  Liveliness liveliness = Liveliness::kAutomatic;
  /// Liveliness lease in seconds; unset = infinite (writer loss then shows only via deadline).
  std::optional<double> lease_s;
  /// Reader side: keep every sample, whatever `history` says (the writers keep theirs). The
  /// topics are keyless, so one reader history holds the samples of all writers: on a topic with
  /// a writer per process (param_event), a keep-last 1 reader that gets two processes' samples at
  /// once keeps one and drops the other's.
  bool reader_keeps_all = false;
};

/// What a reader of `qos` uses: keep-all when reader_keeps_all, else `qos` itself. Applied by
/// Participant to every reader it creates (the middleware's reader and the typed queue).
QosProfile reader_qos(QosProfile qos);

/// Throws std::invalid_argument naming the field and value (depth < 1, deadline or lease <= 0
/// or not finite).
void validate_qos(const QosProfile& qos);

/// What a topic is for, which decides its QoS (SPEC §4).
enum class TopicRole {
  kLoop,                  ///< joint_state, joint_command: the control loop, with a deadline
  kTelemetry,             ///< controller_status, plant_truth: per step, for the recorder and UIs
  kEveryMessage,          ///< param_request, event: none may be lost or overwritten (keep-all)
  kLatestForLateJoiners,  ///< param_event: a late joiner gets the current set
  kAllForLateJoiners,     ///< disturbance: a late joiner gets the whole schedule
};

struct TopicQosTraits {
  std::string_view topic;   ///< suffix ("joint_state")
  TopicRole role;
  double deadline_periods;  ///< kLoop: realtime deadline in control periods
  /// One sample per control step (the loop and telemetry topics).
  constexpr bool per_step() const { return role == TopicRole::kLoop || role == TopicRole::kTelemetry; }
};

/// The row of the QoS table for a topic suffix; throws std::invalid_argument for an unknown one.
const TopicQosTraits& topic_qos_traits(std::string_view topic_suffix);

/// The SPEC §4 default for a topic suffix ("joint_state", ...), for a clock mode and the control
/// period in seconds (deadlines are multiples of it). Throws std::invalid_argument for an unknown
/// topic or a period that is not finite and > 0.
QosProfile default_qos(std::string_view topic_suffix, ClockMode mode, double period_s);

/// "lockstep" | "realtime"; throws std::invalid_argument otherwise.
ClockMode clock_mode_from_string(std::string_view name);

}  // namespace adaptarm::transport
