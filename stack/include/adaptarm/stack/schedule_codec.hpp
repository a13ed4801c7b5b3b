#pragma once
// The scenario schedule on the `disturbance` topic: the supervisor encodes a scenario's events as
// msg::Disturbance samples, the plant decodes them. One place for the mapping both ways.
#include <string>
#include <variant>
#include <vector>

#include "adaptarm/config/scenario_config.hpp"
#include "adaptarm/plant/disturbance.hpp"
#include "adaptarm/transport/messages.hpp"

namespace adaptarm::stack {

using FaultKind = config::FaultEvent::Kind;

/// A fault window on stack time [start, end).
struct ScheduledFault {
  FaultKind kind;
  double start;
  double end;
  double delay_s;
};

/// Removes the torque profile `id`.
struct ClearDisturbance {
  std::string id;
};

using ScheduleItem = std::variant<plant::DisturbanceProfile, config::PayloadEvent, ScheduledFault, ClearDisturbance>;

/// Every event of `scenario` (bound to the arm) as messages, in file order.
std::vector<msg::Disturbance> encode_schedule(const config::ScenarioConfig& scenario);
/// One message back; throws std::invalid_argument naming the field (wrong amplitude size,
/// non-finite values, link out of range).
ScheduleItem decode_schedule_item(const msg::Disturbance& d, int dof);

}  // namespace adaptarm::stack
