#pragma once
/// @file
/// The arm node's parameters (SPEC §11: its safe mode and the realtime deadline grace), declared
/// once in one table (adaptarm/common/parameters.hpp): the run file's keys (load_run_config), the
/// node's validation and live registry (nodes::ArmNode) and the `adaptarm plant` flags all walk
/// visit_arm_parameters, so they share each name, constraint, unit, description and default.
#include <optional>
#include <stdexcept>
#include <string_view>
#include <type_traits>

#include "adaptarm/common/parameters.hpp"

namespace adaptarm::config {

/// What the arm does without a usable command (and on an e-stop).
enum class SafeMode {
  Hold,     ///< brakes: q held, q̇ = 0 (what an arm's holding brakes do)
  Damping,  ///< τ = −D q̇: the arm comes to rest but sinks under gravity
};
/// "hold" or "damping"; throws std::invalid_argument naming any other.
SafeMode safe_mode_from_string(std::string_view name);
std::string_view to_string(SafeMode mode);

/// Defaults: these initial values (SPEC §11: a 10 ms grace at 1 kHz).
struct ArmParameters {
  double damping = 10.0;                ///< N·m·s/rad: D of SafeMode::Damping's τ = −D q̇
  SafeMode safe_mode = SafeMode::Hold;  ///< live as a flag: 0 = hold, 1 = damping
  /// s; realtime: after a missed command deadline the last command is held this long before safe
  /// mode (0 = safe mode at once). Lockstep brakes at once: its miss is already lockstep_deadline_s.
  double deadline_grace = 0.01;
};

/// The table: `visit(spec, &ArmParameters::member)` in the order `adaptarm param` lists them.
/// safe_mode is a flag on the wire and "hold"/"damping" in the run file and on the command line.
template <class Visit>
void visit_arm_parameters(Visit&& visit) {
  using common::Constraint;
  visit(common::number("damping", Constraint::Positive, "N·m·s/rad", "Damping D of the damping safe mode (τ = −D q̇)"),
        &ArmParameters::damping);
  visit(common::flag("safe_mode", "What the arm does without commands: hold (brakes) or damping"),
        &ArmParameters::safe_mode);
  visit(common::number("deadline_grace", Constraint::NonNegative, "s",
                       "Realtime: hold the last command this long after a missed deadline before safe mode "
                       "(0 = safe mode at once)"),
        &ArmParameters::deadline_grace);
}

/// The table's entry for one member (`arm_parameter_spec(&ArmParameters::deadline_grace)`): for
/// code that takes a single value (the grace window) and checks it against the same constraint.
template <class T>
common::ParameterSpec arm_parameter_spec(T ArmParameters::*member) {
  std::optional<common::ParameterSpec> found;
  visit_arm_parameters([&](const common::ParameterSpec& spec, auto visited) {
    if constexpr (std::is_same_v<decltype(visited), T ArmParameters::*>) {
      if (visited == member) found = spec;
    }
  });
  if (!found) throw std::logic_error("arm_parameter_spec: the member is not in visit_arm_parameters");
  return *found;
}

/// The validation half of the table: throws std::invalid_argument "<name> = <value>: <why>" for
/// the first entry whose value breaks its constraint.
void validate(const ArmParameters& parameters);

}  // namespace adaptarm::config
