#pragma once
// Reading one torque-disturbance profile; shared by robot files (the plant's own T_d) and
// scenario files (scheduled disturbances).
#include "adaptarm/plant/disturbance.hpp"
#include "yaml_reader.hpp"

namespace adaptarm::config::detail {

/// Keys: id, kind (sine|step|chirp|noise), amplitude (1 or dof values), omega, omega_end, phase,
/// start, end, sample_period, seed. dof <= 0 accepts any number of amplitudes (arm not known).
plant::DisturbanceProfile read_disturbance(MapReader& r, int dof);

}  // namespace adaptarm::config::detail
