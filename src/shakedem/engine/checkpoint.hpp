// Saving a running simulation and continuing it bit for bit.
// (Part of Simulation<D>: included by engine/simulation.hpp.)
//
// Saved: the State's positions, velocities, angular velocities, forces and
// torques; the step count and the time origin (t = t0 + step dt, so the drives,
// which are functions of t alone, need nothing of their own); the pair list as
// the positions and wall levels it was built from (the search is deterministic:
// built again there, it lists the same pairs in the same order, so the sums
// keep their order); the tangential springs of a law with history, per listed
// pair and wall candidate; the fast path chosen; the integrator's own state.
// Not saved, because no bit depends on it: the thread blocks and their
// measured shares (every split gives the same bits, tests/unit_threads_test.cpp),
// the pair coefficients (a function of the grains), scratch. Nothing in a run
// is random after the fill, so there is no generator state to keep.
#pragma once

#include "shakedem/engine/simulation.hpp"

namespace shakedem {

namespace checkpoint_detail {
template <int D>
std::vector<double> flatten(const std::vector<Vec<D>>& v) {
  std::vector<double> out(v.size() * D);
  for (std::size_t k = 0; k < v.size(); ++k)
    for (int d = 0; d < D; ++d) out[k * D + static_cast<std::size_t>(d)] = v[k][d];
  return out;
}
template <int D>
void unflatten(const std::vector<double>& in, std::vector<Vec<D>>& v) {
  v.resize(in.size() / D);
  for (std::size_t k = 0; k < v.size(); ++k)
    for (int d = 0; d < D; ++d) v[k][d] = in[k * D + static_cast<std::size_t>(d)];
}
}  // namespace checkpoint_detail

template <int D>
inline void Simulation<D>::save(CheckpointWriter& w) const {
  require_initialized();
  w.put_int("sim.dimension", D);
  w.put_int("sim.grains", static_cast<std::int64_t>(s_.n));
  w.put_int("sim.walls", static_cast<std::int64_t>(walls_.size()));
  w.put("sim.dt_s", opt_.dt_s);
  w.put_text("sim.integrator", std::visit([](const auto& i) { return std::string(i.keyword); }, integrator_));
  w.put_int("sim.step", step_);
  w.put("sim.t_origin_s", t_origin_);
  w.put_int("sim.axial", axial_);
  w.put_int("sim.chain", chain_);
  w.put_int("sim.rebuilds", rebuilds_);
  w.put_int("sim.contacts", static_cast<std::int64_t>(contacts_));
  w.put("sim.max_overlap_fraction", max_rel_overlap_);
  w.put("sim.radius_m", s_.radius);
  w.put("sim.mass_kg", s_.mass);
  w.put("sim.position_m", s_.pos);
  w.put("sim.velocity_m_s", s_.vel);
  w.put("sim.force_n", s_.force);
  w.put("sim.angular_velocity_rad_s", s_.angvel);
  w.put("sim.torque_n_m", s_.torque);
  w.put("sim.position_at_build_m", pos_at_build_);
  w.put("sim.wall_level_at_build_m", wall_level_at_build_);
  w.put_int("sim.listed_pairs", static_cast<std::int64_t>(pairs_.size()));
  w.put_int("sim.wall_candidates", static_cast<std::int64_t>(wall_cand_.size()));
  if (history_) {
    w.put("sim.pair_spring_m", checkpoint_detail::flatten<D>(pair_hist_));
    w.put("sim.wall_spring_m", checkpoint_detail::flatten<D>(wall_hist_));
  }
  std::visit([&](const auto& integ) { integ.save(w, s_.n); }, integrator_);
}

template <int D>
inline StartupReport Simulation<D>::resume(const CheckpointReader& r) {
  if (initialized_) throw ParameterError("resume: the simulation is already initialized");
  if (pending_.empty()) throw ParameterError("particles: at least one grain is needed");
  const auto same = [&](std::string_view what, std::int64_t saved, std::int64_t here) {
    if (saved != here) r.fail(fmt::format("{} = {}, this run has {} (another scenario?)", what, saved, here));
  };
  same("sim.dimension", r.i64("sim.dimension"), D);
  same("sim.grains", r.i64("sim.grains"), static_cast<std::int64_t>(pending_.size()));
  same("sim.walls", r.i64("sim.walls"), static_cast<std::int64_t>(walls_.size()));
  if (r.f64("sim.dt_s") != opt_.dt_s)
    r.fail(fmt::format("sim.dt_s = {:g} s, this run has {:g} s", r.f64("sim.dt_s"), opt_.dt_s));
  const std::string integ = std::visit([](const auto& i) { return std::string(i.keyword); }, integrator_);
  if (r.text("sim.integrator") != integ)
    r.fail(fmt::format("sim.integrator = {}, this run has {}", r.text("sim.integrator"), integ));
  layout();  // the grains as added, then the saved values over them
  const std::size_t n = s_.n;
  if (r.f64s("sim.radius_m", n) != s_.radius || r.f64s("sim.mass_kg", n) != s_.mass)
    r.fail("the grains' radii or masses differ from this run's (another scenario?)");
  t_origin_ = r.f64("sim.t_origin_s");
  step_ = r.i64("sim.step");
  if (step_ < 0) r.fail(fmt::format("sim.step = {}: must be >= 0", step_));
  time_ = t_origin_ + static_cast<double>(step_) * opt_.dt_s;
  report_ = startup_report();
  check_time_step();
  s_.vel = r.f64s("sim.velocity_m_s", D * n);
  s_.force = r.f64s("sim.force_n", D * n);
  s_.angvel = r.f64s("sim.angular_velocity_rad_s", kR * n);
  s_.torque = r.f64s("sim.torque_n_m", kR * n);
  axial_ = r.i64("sim.axial") != 0;
  chain_ = r.i64("sim.chain") != 0;
  // The pair list as it was built: the same search at the same positions
  // and wall levels (no springs are carried: they are restored below).
  s_.pos = r.f64s("sim.position_at_build_m", D * n);
  const std::vector<double> levels = r.f64s("sim.wall_level_at_build_m", walls_.size());
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    wall_kin_[w] = walls_[w].drive.at(time_);
    wall_kin_[w].position_m = levels[w];
  }
  const bool history = history_;
  history_ = false;
  rebuild_pairs();
  history_ = history;
  if (chain_) setup_chain();  // its own wall candidates, as initialize() leaves them
  if (static_cast<std::int64_t>(pairs_.size()) != r.i64("sim.listed_pairs") ||
      static_cast<std::int64_t>(wall_cand_.size()) != r.i64("sim.wall_candidates"))
    r.fail("the pair list built again differs from the saved one (another version of the pair search?)");
  rebuilds_ = r.i64("sim.rebuilds");
  s_.pos = r.f64s("sim.position_m", D * n);
  for (std::size_t w = 0; w < walls_.size(); ++w) wall_kin_[w] = walls_[w].drive.at(time_);
  if (history_) {
    checkpoint_detail::unflatten<D>(r.f64s("sim.pair_spring_m", pairs_.size() * D), pair_hist_);
    checkpoint_detail::unflatten<D>(r.f64s("sim.wall_spring_m", wall_cand_.size() * D), wall_hist_);
  }
  contacts_ = static_cast<std::size_t>(r.i64("sim.contacts"));
  max_rel_overlap_ = r.f64("sim.max_overlap_fraction");
  moved_known_ = false;  // needs_rebuild measures the displacements itself (the same max)
  hist_dt_ = opt_.dt_s;
  std::visit(
      [&](auto& integ) {
        StepView view(*this);
        integ.restore(view, r);
      },
      integrator_);
  initialized_ = true;
  return report_;
}

}  // namespace shakedem
