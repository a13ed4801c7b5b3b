#include "disturbance_reader.hpp"

#include <limits>

namespace adaptarm::config::detail {

plant::DisturbanceProfile read_disturbance(MapReader& r, int dof) {
  using Kind = plant::DisturbanceProfile::Kind;
  plant::DisturbanceProfile p;
  p.id = r.string("id");
  const std::string kind = r.choice("kind", {"sine", "step", "chirp", "noise"});
  p.kind = kind == "sine" ? Kind::Sine : kind == "step" ? Kind::Step : kind == "chirp" ? Kind::Chirp : Kind::Noise;
  // dof <= 0: the arm is not known yet (scenario files); bind_scenario() broadcasts later.
  const auto n = static_cast<size_t>(dof > 0 ? dof : 0);
  const auto amplitude = dof > 0 ? r.numbers("amplitude", Bound::Any, {1, n}) : r.numbers("amplitude");
  p.amplitude = Eigen::Map<const Eigen::VectorXd>(amplitude.data(), static_cast<Eigen::Index>(amplitude.size()));
  if (dof > 0 && amplitude.size() == 1) p.amplitude = Eigen::VectorXd::Constant(dof, amplitude[0]);
  p.omega = r.number_or("omega", 1.0, Bound::NonNegative);
  p.omega_end = r.number_or("omega_end", p.omega, Bound::NonNegative);
  p.phase = r.number_or("phase", 0.0);
  p.start = r.number_or("start", 0.0, Bound::NonNegative);
  p.end = r.number_or("end", std::numeric_limits<double>::infinity(), Bound::NonNegative);
  if (r.has("end") && !(p.end > p.start)) r.fail_value("end", "expected end > start", std::to_string(p.end));
  if (kind == "chirp" && !r.has("end")) r.fail("end", "a chirp needs a finite end (its sweep duration)");
  p.sample_period = r.number_or("sample_period", 1e-3, Bound::Positive);
  const int seed = r.integer_or("seed", 0, 0);
  p.seed = static_cast<std::uint64_t>(seed);
  r.finish();
  return p;
}

}  // namespace adaptarm::config::detail
