// Helpers shared by the onset tests (physics_onset_*_test.cpp): the paper's
// column from the built-in scenario, Gamma of a frequency, and the peak plate
// acceleration a protocol's envelope produces.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include "shakedem/experiment/column/onset.hpp"
#include "shakedem/io/scenario.hpp"

namespace onset_test {

inline constexpr double kPi = std::numbers::pi;

// The paper's Table 1 column (built-in default scenario) with N grains.
inline shakedem::ColumnModel paper_column(int balls, double dissipation_s = -1.0) {
  shakedem::Scenario s = shakedem::default_scenario();
  s.model.column.balls = balls;
  if (dissipation_s >= 0.0) s.model.sim.contact.dissipation_s = dissipation_s;
  shakedem::finalize(s);
  return s.model;
}

inline double gravity(const shakedem::ColumnModel& m) { return m.sim.gravity_m_s2; }

// Gamma = A w^2 / g at frequency f.
inline double gamma_at(const shakedem::ColumnModel& m, double amplitude_m, double f_hz) {
  const double w = 2.0 * kPi * f_hz;
  return amplitude_m * w * w / gravity(m);
}

// The amplitude whose quasi-static onset A w^2 = g lies at f.
inline double amplitude_for(const shakedem::ColumnModel& m, double f_hz) {
  const double w = 2.0 * kPi * f_hz;
  return gravity(m) / (w * w);
}

// max over the run of (-plate acceleration) / (A w^2) - 1: how far the
// envelope's curvature pushes the plate's peak downward acceleration beyond
// the steady A w^2. For e = (1 - cos(pi t/T))/2 the acceleration just before
// T is -A (w^2 + (pi/T)^2 / 2), so with T = n periods this is 1/(8 n^2)
// (1.25e-3 for the default n = 10). Sampled at 2e5 points per run, which
// resolves the peak to far better than 1e-6.
inline double envelope_overshoot(const shakedem::OnsetOptions& opt, double amplitude_m, double f_hz) {
  const shakedem::ProtocolRun run = shakedem::protocol_run(opt, amplitude_m, f_hz);
  const double w = 2.0 * kPi * f_hz;
  double peak = 0.0;
  const int samples = 200000;
  for (int k = 0; k <= samples; ++k) {
    const double t = run.duration_s * k / samples;
    peak = std::max(peak, -run.drive.at(t).acceleration_m_s2);
  }
  return peak / (amplitude_m * w * w) - 1.0;
}

}  // namespace onset_test
