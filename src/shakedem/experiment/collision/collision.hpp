// Head-on collision of two equal grains, simulated: the engine's own
// measurement of restitution, contact time and maximum overlap, to compare
// with model/restitution_theory.hpp.
//
// Two grains touch at t = 0 and approach at relative speed v along x; no
// gravity, no walls, no rotation (a head-on impact applies no torque). The
// contact ends when the force would turn attractive (clamped law) or when the
// overlap returns to zero (unclamped law); the end time is interpolated
// linearly between the two steps around it.
#pragma once

#include <atomic>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "shakedem/model/material.hpp"
#include "shakedem/model/model.hpp"
#include "shakedem/model/restitution_theory.hpp"

namespace shakedem {

struct CollisionSpec {
  double speed_m_s = 0.1;         // impact (relative) speed v
  double radius_m = 12.5e-3;      // R of both grains
  Material material{};
  ContactSpec contact{};
  std::string integrator = "gear5";
  double gear_c0 = 19.0 / 90.0;
  double dt_s = 0.0;              // 0: elastic contact time / steps_per_contact
  double steps_per_contact = 2000;
  const std::atomic<bool>* interrupted = nullptr;  // set: the collision stops at the next step
};

struct CollisionResult {
  double restitution = 0;     // -(v_rel after) / (v_rel before) [-]
  double contact_time_s = 0;  // [s]
  double max_overlap_m = 0;   // [m]
  double dt_s = 0;            // the step used [s]
  long steps = 0;
  bool interrupted = false;   // stopped by spec.interrupted: no result
};

// The collision's time step: spec.dt_s, or with dt_s = 0 the law's contact
// time / steps_per_contact, and at most 1/20 of its damping time (strong
// dissipation); the run is 50 contact times. NaN, 0 or inf where the inputs
// are out of a double's range.
struct CollisionStep {
  double contact_time_s = 0;  // the law's estimate at the impact speed [s]
  double damping_time_s = 0;  // [s]
  double dt_s = 0;            // [s]
  double steps = 0;           // 50 contact times, and 1000 steps [-]
};
CollisionStep collision_step(const CollisionSpec& spec);

// The step and run length finite and within kMaxCollisionSteps, else a
// ParameterError naming the collision's inputs (scenario keys) and the
// numbers derived from them; the speed is named speed_key. Returns the step
// it checked.
CollisionStep check_collision_step(const CollisionSpec& spec, std::string_view speed_key = "collision.speed_m_s");

// The most steps one collision may take (a ParameterError beyond).
inline constexpr double kMaxCollisionSteps = 1e9;
CollisionResult simulate_collision(const CollisionSpec& spec);

// Two equal grains of radius R [m]: rho with R_eff = R / 2, m_eff = m / 2.
PairCoefficients equal_pair(double radius_m, const Material& material);

// One collision simulated and, where the normal law has one
// (hertz_brilliantov: model/restitution_theory.hpp), its theory.
struct CollisionPoint {
  double speed_m_s = 0;  // [m/s]
  CollisionResult sim{};
  bool has_theory = false;
  double damping_parameter_a = NAN;               // a = A_d (rho/m_eff)^(2/5) v^(1/5) [-]
  CollisionOutcome theory{NAN, NAN, NAN};         // restitution [-], contact time [s], max overlap [m]
};
CollisionPoint collide_with_theory(const CollisionSpec& spec);

// The theory alone at spec.speed_m_s (no simulation); has_theory false, NaNs,
// for a law without one or a collision the theory cannot finish.
CollisionPoint collision_theory(const CollisionSpec& spec);

// A collision run's finished points as columns of exact values, the records
// `collision.*` of its checkpoint (docs/checkpoint.md), and back.
struct CollisionColumns {
  std::vector<double> speed_m_s, restitution, contact_time_s, max_overlap_m, dt_s;
  std::vector<std::int64_t> steps, has_theory;
  std::vector<double> damping_parameter_a, theory_restitution, theory_contact_time_s, theory_max_overlap_m;
};
CollisionColumns to_columns(const std::vector<CollisionPoint>& points);
std::vector<CollisionPoint> from_columns(const CollisionColumns& c);

}  // namespace shakedem
