#pragma once
// Reading controller settings (internal to adaptarm_config): shared by controller files and the
// `controller_overrides` of run files, so both accept exactly the same keys.
#include "adaptarm/controller/config.hpp"
#include "yaml_reader.hpp"

namespace adaptarm::config::detail {

/// Reads `frame` and the per-type sections (rbf_smc, rbf_global, adaptive_fuzzy, wavelet) of `r`
/// onto `c`, whose type is already set; absent keys keep c's values. A section for another type
/// is refused, or with `any_type` checked and ignored (a run's overrides name every method).
void read_controller_sections(MapReader& r, controller::ControllerConfig& c, int dof, bool any_type);

}  // namespace adaptarm::config::detail
