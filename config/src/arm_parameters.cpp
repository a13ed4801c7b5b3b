#include "adaptarm/config/arm_parameters.hpp"

#include <stdexcept>
#include <string>
#include <type_traits>

namespace adaptarm::config {

SafeMode safe_mode_from_string(std::string_view name) {
  if (name == "hold") return SafeMode::Hold;
  if (name == "damping") return SafeMode::Damping;
  throw std::invalid_argument("safe_mode: expected 'hold' or 'damping', got '" + std::string(name) + "'");
}

std::string_view to_string(SafeMode mode) { return mode == SafeMode::Hold ? "hold" : "damping"; }

void validate(const ArmParameters& parameters) {
  visit_arm_parameters([&](const common::ParameterSpec& spec, auto member) {
    if constexpr (std::is_same_v<decltype(member), double ArmParameters::*>) {
      common::require_valid(spec, "", parameters.*member);
    }  // SafeMode: every value is one of the two
  });
}

}  // namespace adaptarm::config
