#include "adaptarm/stack/schedule_codec.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>


namespace adaptarm::stack {
namespace {

using Kind = msg::DisturbanceKind;

// The wire has no infinity convention of its own: end_s <= start_s means "never ends".
double wire_end(double end) { return std::isfinite(end) ? end : 0.0; }
double profile_end(double start, double end) {
  return end > start ? end : std::numeric_limits<double>::infinity();
}

void require_finite(const msg::Disturbance& d) {
  for (double v : {d.omega, d.omega_end, d.phase, d.start_s, d.end_s, d.sample_period_s, d.mass_kg, d.delay_s}) {
    if (!std::isfinite(v)) throw std::invalid_argument("Disturbance '" + d.id + "': non-finite field");
  }
  for (double a : d.amplitude) {
    if (!std::isfinite(a)) throw std::invalid_argument("Disturbance '" + d.id + "'.amplitude: non-finite value");
  }
}

}  // namespace

std::vector<msg::Disturbance> encode_schedule(const config::ScenarioConfig& scenario) {
  std::vector<msg::Disturbance> out;
  for (const auto& p : scenario.disturbances) {
    msg::Disturbance d;
    d.id = p.id;
    d.kind = p.kind == plant::DisturbanceProfile::Kind::Sine    ? Kind::kSine
             : p.kind == plant::DisturbanceProfile::Kind::Step  ? Kind::kStep
             : p.kind == plant::DisturbanceProfile::Kind::Chirp ? Kind::kChirp
                                                                : Kind::kNoise;
    d.amplitude.assign(p.amplitude.data(), p.amplitude.data() + p.amplitude.size());
    d.omega = p.omega;
    d.omega_end = p.omega_end;
    d.phase = p.phase;
    d.start_s = p.start;
    d.end_s = wire_end(p.end);
    d.sample_period_s = p.sample_period;
    d.seed = p.seed;
    out.push_back(d);
  }
  int n = 0;
  for (const auto& p : scenario.payloads) {
    msg::Disturbance d;
    d.id = "payload" + std::to_string(n++);
    d.kind = Kind::kPayload;
    d.start_s = p.at;
    d.link = p.link;
    d.mass_kg = p.mass_kg;
    out.push_back(d);
  }
  n = 0;
  for (const auto& f : scenario.faults) {
    msg::Disturbance d;
    d.id = "fault" + std::to_string(n++);
    d.kind = f.kind == FaultKind::DropCommands    ? Kind::kDropCommands
             : f.kind == FaultKind::DelayCommands ? Kind::kDelayCommands
                                                  : Kind::kFreezeState;
    d.start_s = f.at;
    d.end_s = f.at + f.duration;
    d.delay_s = f.delay_s;
    out.push_back(d);
  }
  return out;
}

ScheduleItem decode_schedule_item(const msg::Disturbance& d, int dof) {
  require_finite(d);
  switch (d.kind) {
    case Kind::kSine:
    case Kind::kStep:
    case Kind::kChirp:
    case Kind::kNoise: {
      if (d.amplitude.size() != static_cast<std::size_t>(dof)) {
        throw std::invalid_argument("Disturbance '" + d.id + "'.amplitude: expected " + std::to_string(dof) +
                                    " values, got " + std::to_string(d.amplitude.size()));
      }
      plant::DisturbanceProfile p;
      p.id = d.id;
      p.kind = d.kind == Kind::kSine    ? plant::DisturbanceProfile::Kind::Sine
               : d.kind == Kind::kStep  ? plant::DisturbanceProfile::Kind::Step
               : d.kind == Kind::kChirp ? plant::DisturbanceProfile::Kind::Chirp
                                        : plant::DisturbanceProfile::Kind::Noise;
      p.amplitude = Eigen::Map<const Eigen::VectorXd>(d.amplitude.data(), static_cast<Eigen::Index>(d.amplitude.size()));
      p.omega = d.omega;
      p.omega_end = d.omega_end;
      p.phase = d.phase;
      p.start = d.start_s;
      p.end = profile_end(d.start_s, d.end_s);
      p.sample_period = d.sample_period_s > 0 ? d.sample_period_s : 1e-3;
      p.seed = d.seed;
      return p;
    }
    case Kind::kPayload:
      if (d.link < 0 || d.link >= dof) {
        throw std::invalid_argument("Disturbance '" + d.id + "'.link: expected 0.." + std::to_string(dof - 1) +
                                    ", got " + std::to_string(d.link));
      }
      if (d.mass_kg < 0) throw std::invalid_argument("Disturbance '" + d.id + "'.mass_kg: must be >= 0");
      return config::PayloadEvent{d.start_s, d.link, d.mass_kg};
    case Kind::kClear:
      return ClearDisturbance{d.id};
    case Kind::kDropCommands:
    case Kind::kDelayCommands:
    case Kind::kFreezeState: {
      const FaultKind k = d.kind == Kind::kDropCommands    ? FaultKind::DropCommands
                          : d.kind == Kind::kDelayCommands ? FaultKind::DelayCommands
                                                           : FaultKind::FreezeState;
      if (!(d.end_s > d.start_s)) throw std::invalid_argument("Disturbance '" + d.id + "'.end_s: must be > start_s");
      return ScheduledFault{k, d.start_s, d.end_s, d.delay_s};
    }
  }
  throw std::invalid_argument("Disturbance '" + d.id + "'.kind: unknown value");
}

}  // namespace adaptarm::stack
