#pragma once
// The period both plant benchmarks time: the paper's 0.5 sin t disturbance on every joint, q = 0.1,
// q̇ = 0, τ = 0, one step of `period` per iteration. Sim: plant::ArmSimulator or
// plant::MujocoSimulator (the same disturbances()/reset()/step()/q()).
#include <benchmark/benchmark.h>

#include <Eigen/Core>

#include "adaptarm/plant/disturbance.hpp"

template <class Sim>
void run_plant_period(benchmark::State& state, Sim& sim, double period = 1e-3) {
  const int n = sim.model().dof();
  adaptarm::plant::DisturbanceProfile sine;
  sine.id = "paper";
  sine.amplitude = Eigen::VectorXd::Constant(n, 0.5);
  sim.disturbances().add(sine);
  sim.reset(Eigen::VectorXd::Constant(n, 0.1), Eigen::VectorXd::Zero(n));
  const Eigen::VectorXd tau = Eigen::VectorXd::Zero(n);
  for (auto _ : state) {
    sim.step(tau, period);
    benchmark::DoNotOptimize(sim.q().data());
  }
}
