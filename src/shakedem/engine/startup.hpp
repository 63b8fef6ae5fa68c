// Start-up: the state laid out from the grains added, and the report of the
// time scales (contact time, damping time, restitution) the step is checked against.
// (Part of Simulation<D>: included by engine/simulation.hpp.)
#pragma once

#include "shakedem/engine/simulation.hpp"

namespace shakedem {

template <int D>
inline void Simulation<D>::layout() {
  const std::size_t n = pending_.size();
  s_.n = n;
  s_.pos.assign(D * n, 0.0);
  s_.vel.assign(D * n, 0.0);
  s_.force.assign(D * n, 0.0);
  s_.angvel.assign(kR * n, 0.0);
  s_.torque.assign(kR * n, 0.0);
  s_.radius.resize(n);
  s_.mass.resize(n);
  s_.inertia.resize(n);
  s_.inv_mass.resize(n);
  s_.inv_inertia.resize(n);
  s_.material.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Pending& p = pending_[i];
    s_.template scatter<D>(s_.pos, i, p.pos);
    s_.template scatter<D>(s_.vel, i, p.vel);
    s_.template scatter<kR>(s_.angvel, i, p.angvel);
    s_.radius[i] = p.radius;
    s_.mass[i] = p.mass;
    s_.inertia[i] = p.inertia;
    s_.inv_mass[i] = 1.0 / p.mass;
    s_.inv_inertia[i] = 1.0 / p.inertia;
    s_.material[i] = p.material;
  }
  pending_.clear();
  pending_.shrink_to_fit();
  max_radius_ = *std::max_element(s_.radius.begin(), s_.radius.end());
  inv_radius_.resize(n);
  for (std::size_t i = 0; i < n; ++i) inv_radius_[i] = 1.0 / s_.radius[i];
  skin_ = opt_.skin_fraction * max_radius_;
  pos_at_build_.assign(D * n, 0.0);
  wall_kin_.assign(walls_.size(), Kinematics{});
  pairs_.reserve(4 * n);
  // Identical grains (one radius, one mass, one material): every pair has
  // the same coefficients, kept once (coef_mask_ = 0) instead of streamed
  // with the list (16 B per pair every step).
  uniform_pairs_ = n > 0;
  for (std::size_t i = 1; i < n && uniform_pairs_; ++i)
    uniform_pairs_ = s_.radius[i] == s_.radius[0] && s_.mass[i] == s_.mass[0] && s_.material[i] == s_.material[0];
  coef_mask_ = uniform_pairs_ ? 0 : ~std::size_t{0};
  pair_coef_.reserve(uniform_pairs_ ? 1 : 4 * n);
  pair_inv_rmin_.reserve(4 * n);
  touching_.reserve(4 * n);
  pair_row_.assign(n + 1, 0);
  if (history_) {
    for (auto* v : {&pair_hist_, &old_pair_hist_}) v->reserve(4 * n);
    old_pairs_.reserve(4 * n);
    for (auto* v : {&wall_hist_, &old_wall_hist_}) v->reserve(walls_.size() * n);
    old_wall_cand_.reserve(walls_.size() * n);
  }
  parallel_ = can_thread_ = threads_ > 1 && n >= opt_.parallel_min_grains;
  governor_ = ThreadGovernor{};
  if (parallel_) {
    bnd_.reserve(n);
    bnd_out_.reserve(n * kPairSlot);
    bnd_hit_.reserve(n);
    incoming_.reserve(n);
    part_.assign(static_cast<std::size_t>(threads_) + 1, 0);
    moved2_.assign(static_cast<std::size_t>(threads_) * kLineDoubles, 0.0);
    share_.assign(static_cast<std::size_t>(threads_), 1.0 / threads_);
    speed_.assign(static_cast<std::size_t>(threads_), 0.0);
    block_time_s_.assign(static_cast<std::size_t>(threads_) * kLineDoubles, 0.0);
    row_cost_.assign(n + 1, 0.0);
    part_bnd_.assign(static_cast<std::size_t>(threads_) + 1, 0);
    incoming_begin_.assign(static_cast<std::size_t>(threads_) + 1, 0);
    wall_part_.assign(walls_.size() * (static_cast<std::size_t>(threads_) + 1), 0);
  }
  wall_cand_.reserve(walls_.size() * n);
  wall_cand_begin_.assign(walls_.size() + 1, 0);
  wall_level_at_build_.assign(walls_.size(), 0.0);
  // Grain-wall coefficients never change: computed once (wall_coef_[w * n + i]).
  wall_coef_.resize(walls_.size() * n);
  for (std::size_t w = 0; w < walls_.size(); ++w)
    for (std::size_t i = 0; i < n; ++i) wall_coef_[w * n + i] = wall_coefficients(i, w);
}

// Elastic Hertz contact time for every grain with a copy of itself and with
// each wall (the shortest contacts a grain can have); the damped time and
// restitution from the theory for the shortest. Linear dashpot: closed form.
template <int D>
inline StartupReport Simulation<D>::startup_report() const {
  StartupReport r;
  r.typical_speed_m_s = opt_.typical_speed_m_s;
  r.normal_law = keyword_of(normal_);
  r.tangential_law = keyword_of(tangential_);
  r.integrator = std::visit([](const auto& i) -> std::string { return i.keyword; }, integrator_);
  const double v = opt_.typical_speed_m_s;
  double best = INFINITY, best_damping = INFINITY;
  PairCoefficients best_pc{1, 1};
  auto consider = [&](PairCoefficients pc) {
    const double tc = contact_time_estimate(pc, v);
    if (tc < best) best = tc, best_pc = pc;
    best_damping = std::min(best_damping, damping_time_estimate(pc, v));
  };
  for (std::size_t i = 0; i < s_.n; ++i) {
    const double r_eff = 0.5 * s_.radius[i];
    consider({hertz_prefactor(estar(s_.material[i], s_.material[i]), r_eff), 0.5 * s_.mass[i]});
    for (std::size_t w = 0; w < walls_.size(); ++w) consider(wall_coefficients(i, w));
  }
  r.contact_time_s = best;
  r.damping_time_s = best_damping;
  r.dt_over_contact_time = opt_.dt_s / best;
  r.dt_over_damping_time = opt_.dt_s / best_damping;
  // The restitution of the shortest contact at the typical speed, by the
  // law's own theory (a numerical integration for Hertz: off in searches).
  if (opt_.report_restitution)
    r.restitution = std::visit([&](const auto& law) { return law.restitution_of(best_pc, v); }, normal_);
  return r;
}

// The shortest time scales of the normal law at impact speed v: its traits
// (model/laws/*.hpp).
template <int D>
inline double Simulation<D>::damping_time_estimate(const PairCoefficients& pc, double v) const {
  return std::visit([&](const auto& law) { return law.damping_time(pc, v); }, normal_);
}

template <int D>
inline double Simulation<D>::contact_time_estimate(const PairCoefficients& pc, double v) const {
  return std::visit([&](const auto& law) { return law.contact_time(pc, v); }, normal_);
}

// initialize() and resume(): dt against the contact and damping times.
template <int D>
inline void Simulation<D>::check_time_step() const {
  if (report_.dt_over_contact_time > opt_.max_dt_fraction)
    throw ParameterError(fmt::format(
        "dt_s = {:g} s: must be <= {:g} x contact time = {:.3g} s (shortest elastic contact at the typical speed "
        "{:g} m/s); dt / contact time = {:.3g}",
        opt_.dt_s, opt_.max_dt_fraction, report_.contact_time_s, opt_.typical_speed_m_s,
        report_.dt_over_contact_time));
  if (report_.dt_over_damping_time > opt_.max_dt_fraction)
    throw ParameterError(fmt::format(
        "dt_s = {:g} s: must be <= {:g} x damping time m_eff / c = {:.3g} s (the dissipation is so strong that "
        "the explicit step would be unstable); dt / damping time = {:.3g}",
        opt_.dt_s, opt_.max_dt_fraction, report_.damping_time_s, report_.dt_over_damping_time));
}

}  // namespace shakedem
