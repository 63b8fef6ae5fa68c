// The running simulation: state, walls, contact model, integrator and the loop.
//
// Scenarios build one (add_particle, add_wall), call initialize(), and then
// observe it through run()'s after-step hook; they never reach into the loop.
// Everything in SI units. D = 2: discs in the x-y plane (y up); D = 3: spheres
// (z up). Gravity points along -axis D-1 by default.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <numbers>
#include <limits>
#include <stdexcept>
#include <utility>
#include <string>
#include <variant>
#include <vector>

#include <omp.h>

#include "shakedem/model/material.hpp"
#include "shakedem/model/model.hpp"
#include "shakedem/model/restitution_theory.hpp"
#include "shakedem/base/error.hpp"
#include "shakedem/engine/state.hpp"
#include "shakedem/base/vec.hpp"
#include "shakedem/engine/loops/chain.hpp"
#include "shakedem/engine/neighbor/pair_search.hpp"
#include "shakedem/engine/neighbor/pair_search_choice.hpp"
#include "shakedem/geometry/wall.hpp"
#include "shakedem/engine/integrate/gear5.hpp"
#include "shakedem/engine/integrate/velocity_verlet.hpp"

namespace shakedem {

using Integrator = std::variant<Gear5, VelocityVerlet>;

// Integrator by keyword: gear5 (c0 = gear_c0), velocity_verlet.
inline Integrator make_integrator(const std::string& keyword, double gear_c0) {
  if (keyword == Gear5::keyword) return Gear5(gear_c0);
  if (keyword == VelocityVerlet::keyword) return VelocityVerlet{};
  keyword_fail("integrator", keyword, "must be one of gear5, velocity_verlet");
}

// Moment of inertia I = k m R^2 of a grain: a solid sphere (k = 2/5, the
// paper's grains) or a disc (k = 1/2). The mass is always the sphere's,
// (4/3) pi R^3 density: the paper's grains are balls even in 2D.
enum class InertiaShape { sphere, disc };
inline double inertia_factor(InertiaShape s) { return s == InertiaShape::sphere ? 0.4 : 0.5; }
inline InertiaShape inertia_shape_from(const std::string& keyword) {
  if (keyword == "sphere") return InertiaShape::sphere;
  if (keyword == "disc") return InertiaShape::disc;
  keyword_fail("particles.inertia", keyword, "must be one of sphere, disc");
}

struct SimulationOptions {
  double dt_s = 1e-6;
  double gravity_m_s2 = 9.81;             // magnitude, along -axis D-1
  ContactSpec contact{};
  std::string integrator = "gear5";
  double gear_c0 = kGearC0VelocityDependent;
  double typical_speed_m_s = 1.0;         // for the time-step check and the start-up report
  double max_dt_fraction = 0.1;           // dt must be <= this * contact time at the typical speed
  double max_overlap_fraction = 0.1;      // runaway: overlap > this * smaller radius stops the run
  double skin_fraction = 0.2;             // Verlet skin = this * largest radius
  bool axial_fast_path = true;            // use the exact 1D kernel when the grains are on one vertical line
  bool chain_fast_path = true;            // ... and the chain kernel when they are numbered bottom to top
  bool report_restitution = true;         // initialize() computes the restitution at the typical speed (theory)
  // OpenMP threads of the force loop and the integrator: 1 serial (default),
  // 0 all cores, n > 1 that many. Used only with 2+ threads and from
  // parallel_min_grains grains on; the results never depend on it.
  int threads = 1;
  // With 2+ threads and from this many grains on, the general contact loop
  // and the integrator run in parallel: the grains are split into one block
  // of consecutive indices per thread, each thread sums its own grains' forces
  // in the serial loop's order, and the few pairs that join two blocks are
  // computed first into slots (engine/simulation.hpp, threaded_contact_loop).
  // Same bits as the serial loop for any thread count: the choice is about
  // speed only (small systems do not pay for a parallel region).
  std::size_t parallel_min_grains = 1000;
  // Every this many steps of a parallel run, the blocks are cut again so that
  // each thread's share of the estimated work follows its measured speed (its
  // block time over the last steps): on a machine whose cores run at
  // different speeds (a shared host), the faster core takes more grains
  // instead of waiting for the slower one. 0: shares fixed at 1 / threads.
  // Speed only: the bits do not depend on where the blocks are cut.
  int rebalance_every = 50;
  // Verlet-list builder: auto (all_pairs below kPairSearchCrossover grains,
  // cell_list from it on), all_pairs, cell_list. Same pairs, same order, same
  // results; only the cost of a rebuild differs.
  std::string pair_search = "auto";
};

// What initialize() reports (and what a user should read before a long run).
struct StartupReport {
  double contact_time_s = 0;         // shortest elastic contact at the typical speed
  double dt_over_contact_time = 0;   // dt / contact_time_s
  double damping_time_s = 0;         // shortest dashpot time m_eff / c (INFINITY without damping)
  double dt_over_damping_time = 0;   // dt / damping_time_s
  double restitution = 1;            // restitution of that contact at the typical speed (NaN: not computed)
  double typical_speed_m_s = 0;
  std::string normal_law, tangential_law, integrator;
};

template <int D>
class Simulation {
 public:
  static constexpr int kR = kRot<D>;
  using V = Vec<D>;
  using A = Vec<kR>;

  explicit Simulation(SimulationOptions opt, std::vector<Material> materials = {Material{}})
      : opt_(std::move(opt)),
        materials_(std::move(materials)),
        normal_(make_normal_law(opt_.contact)),
        tangential_(make_tangential_law(opt_.contact)),
        integrator_(make_integrator(opt_.integrator, opt_.gear_c0)),
        search_(make_pair_search<D>(opt_.pair_search)) {
    require_positive("dt_s", opt_.dt_s, "s");
    require_finite("gravity_m_s2", opt_.gravity_m_s2, "m/s^2");
    require_positive("typical_speed_m_s", opt_.typical_speed_m_s, "m/s");
    require_open_range("max_dt_fraction", opt_.max_dt_fraction, "", 0.0, 1.0);
    require_open_range("max_overlap_fraction", opt_.max_overlap_fraction, "", 0.0, 1.0);
    require_positive("skin_fraction", opt_.skin_fraction, "");
    if (opt_.threads < 0)
      parameter_fail("threads", opt_.threads, "", "must be an integer >= 0 (0: all cores, 1: serial, n: n threads)");
    if (opt_.rebalance_every < 0)
      parameter_fail("rebalance_every", opt_.rebalance_every, "steps", "must be an integer >= 0 (0: never)");
    threads_ = opt_.threads == 0 ? std::max(1, omp_get_num_procs()) : opt_.threads;
    if (materials_.empty()) throw ParameterError("materials: at least one material is needed");
    for (std::size_t m = 0; m < materials_.size(); ++m) materials_[m].validate("materials." + materials_[m].name);
    const std::size_t nm = materials_.size();
    estar_.resize(nm * nm);
    for (std::size_t a = 0; a < nm; ++a)
      for (std::size_t b = 0; b < nm; ++b) estar_[a * nm + b] = effective_modulus(materials_[a], materials_[b]);
    gravity_[D - 1] = -opt_.gravity_m_s2;
    history_ = std::visit([](const auto& tl) { return std::decay_t<decltype(tl)>::kHistory; }, tangential_);
  }

  // Adds a grain; returns its index. Before initialize() only.
  std::size_t add_particle(const V& position, double radius_m, int material = 0, const V& velocity = {},
                           const A& angular_velocity = {}, InertiaShape shape = InertiaShape::sphere) {
    if (initialized_) throw ParameterError("add_particle: the simulation is already initialized");
    const std::string key = "particle[" + std::to_string(pending_.size()) + "]";
    require_positive(key + ".radius_m", radius_m, "m");
    if (material < 0 || static_cast<std::size_t>(material) >= materials_.size())
      parameter_fail(key + ".material", material, "", "must index the material table (0 .. " +
                                                          std::to_string(materials_.size() - 1) + ")");
    for (int d = 0; d < D; ++d) {
      require_finite(key + ".position_m", position[d], "m");
      require_finite(key + ".velocity_m_s", velocity[d], "m/s");
    }
    const double mass = 4.0 / 3.0 * std::numbers::pi * radius_m * radius_m * radius_m *
                        materials_[static_cast<std::size_t>(material)].density_kg_m3;
    pending_.push_back({position, velocity, angular_velocity, radius_m, mass,
                        inertia_factor(shape) * mass * radius_m * radius_m, material});
    return pending_.size() - 1;
  }

  void add_wall(Wall<D> wall) {
    if (initialized_) throw ParameterError("add_wall: the simulation is already initialized");
    wall.validate();
    if (wall.material < 0 || static_cast<std::size_t>(wall.material) >= materials_.size())
      parameter_fail("wall." + wall.name + ".material", wall.material, "", "must index the material table");
    walls_.push_back(std::move(wall));
  }

  void set_pair_search(std::unique_ptr<PairSearch<D>> search) { search_ = std::move(search); }
  // The search that builds the pair list: all_pairs or cell_list (auto
  // resolved for the grains added so far), or the name() of the one given to
  // set_pair_search.
  std::string_view pair_search_name() const {
    const std::string_view name = search_->name();
    if (name == "auto") return auto_pair_search(initialized_ ? s_.n : pending_.size());
    return name;
  }

  // Lays out the state, checks the time step against the contact time, computes
  // the forces at t = 0 and starts the integrator. Throws ParameterError if dt
  // is too large.
  StartupReport initialize(double t0 = 0.0) {
    if (pending_.empty()) throw ParameterError("particles: at least one grain is needed");
    layout();
    t_origin_ = time_ = t0;
    report_ = startup_report();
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
    for (std::size_t w = 0; w < walls_.size(); ++w) wall_kin_[w] = walls_[w].drive.at(time_);
    axial_ = opt_.axial_fast_path && detect_axial();
    rebuild_pairs();
    chain_ = axial_ && opt_.chain_fast_path && detect_chain();
    if (chain_) setup_chain();
    hist_dt_ = 0.0;  // the forces at t0: no tangential displacement has built up yet
    compute_forces(time_);
    hist_dt_ = opt_.dt_s;
    std::visit([this](auto& integ) { integ.initialize(*this); }, integrator_);
    initialized_ = true;
    return report_;
  }

  // Advances `steps` time steps; after each, calls after_step(*this) and stops
  // early when it returns false. Returns the number of steps taken.
  template <class AfterStep>
  std::int64_t run(std::int64_t steps, AfterStep&& after_step) {
    return run_every(steps, 1, std::forward<AfterStep>(after_step));
  }
  // Without an observer: only the last step's state is looked at, so the
  // integrator may skip what only an observer needs (Gear5::step, observed).
  // The same bits as observing every step.
  std::int64_t run(std::int64_t steps) {
    return run_every(steps, std::numeric_limits<std::int64_t>::max(), [](const Simulation&) { return true; });
  }
  // after_step(*this) only after the steps that end at a multiple of `every`
  // (step_count() % every == 0) and after the last one; stops early when it
  // returns false. Returns the number of steps taken. For observers that
  // sample every so many steps: the steps between are not observed, so the
  // integrator may skip what only an observer needs (Gear5::step, observed).
  template <class AfterStep>
  std::int64_t run_every(std::int64_t steps, std::int64_t every, AfterStep&& after_step) {
    require_initialized();
    if (every < 1) throw std::invalid_argument("Simulation::run_every: every must be >= 1");
    return std::visit(
        [&](auto& integ) {
          std::int64_t k = 0;
          while (k < steps) {
            const bool observed = k + 1 == steps || (step_ + 1) % every == 0;
            integ.step(*this, observed);
            ++k;
            if (observed && !after_step(static_cast<const Simulation&>(*this))) break;
          }
          return k;
        },
        integrator_);
  }

  // Steps that cover `duration_s`: ceil(duration / dt), ignoring the rounding
  // of the division (0.05 s / 1e-6 s is 50000 steps, not 50001).
  std::int64_t steps_for(double duration_s) const {
    const double q = duration_s / opt_.dt_s;
    const double r = std::nearbyint(q);
    return static_cast<std::int64_t>(std::abs(q - r) <= 1e-9 * std::max(1.0, r) ? r : std::ceil(q));
  }

  // --- used by the integrators (only they write the State: Gear-5 keeps the
  // next step's prediction between steps, so a change made between steps would be lost)
  State<D>& state() { return s_; }
  double dt() const { return opt_.dt_s; }
  // Axial mode: every grain on one vertical line, at rest sideways, not
  // rotating, no wall it could touch other than horizontal ones. Then every
  // lateral force and torque is exactly zero at every step (the contact
  // normals are exactly vertical, the tangential velocities exactly zero), so
  // integrating the vertical component alone gives bit-identical results.
  bool axial() const { return axial_; }
  // Chain mode (axial mode with the grains numbered bottom to top): the
  // contacts are the pairs (k, k+1), see engine/loops/chain.hpp; no pair list.
  bool chain() const { return chain_; }
  std::size_t first_moving_component() const { return axial_ ? D - 1 : 0; }
  bool rotation_moves() const { return !axial_; }
  // Threads the integrator may use for its element-wise loops (1 unless the
  // loop runs in parallel: small systems and one thread never open a region).
  int parallel_threads() const { return parallel_ ? threads_ : 1; }
  // Thread t's block of grains [a, e) in a parallel run (runs_parallel()):
  // its share of the contact loop, and of the integrator, which updates the
  // same grains so that every core works on the lines it wrote.
  std::pair<std::size_t, std::size_t> thread_block(int t) const {
    return {part_[static_cast<std::size_t>(t)], part_[static_cast<std::size_t>(t) + 1]};
  }
  // The integrators' hooks (engine/integrate/integrator_threads.hpp): grains [a, e)
  // of block t now hold the positions of the next force evaluation. In a
  // parallel run their largest displacement since the last build is noted by
  // the thread that wrote them, while the lines are in its cache, so that
  // needs_rebuild does not open a parallel region to read them all again.
  // (The same max as needs_rebuild's own: the same rebuilds, the same bits.)
  void positions_written(std::size_t t, std::size_t a, std::size_t e) {
    if (parallel_) moved2_[t * kLineDoubles] = max_displacement2(a, e);
  }
  void positions_complete() { moved_known_ = parallel_; }

  // Builds of the pair list so far (initialize() makes the first).
  std::int64_t rebuild_count() const { return rebuilds_; }
  // Cuts the blocks of a parallel run again so that block t gets shares[t] /
  // sum(shares) of the estimated work (rebalance does this from measured
  // speeds; a test may force any cut). One positive share per thread.
  void set_block_shares(const std::vector<double>& shares) {
    if (!parallel_) return;
    if (shares.size() != static_cast<std::size_t>(threads_))
      throw std::invalid_argument("set_block_shares: one share per thread");
    double sum = 0.0;
    for (const double x : shares) {
      if (!(x > 0.0) || !std::isfinite(x)) throw std::invalid_argument("set_block_shares: shares must be > 0");
      sum += x;
    }
    for (std::size_t t = 0; t < shares.size(); ++t) share_[t] = shares[t] / sum;
    build_parts();
  }
  // Each block's share of the estimated work now (one per thread; empty
  // when the run is not parallel): 1 / threads until rebalance moves them.
  const std::vector<double>& block_shares() const { return share_; }
  // Pairs between two blocks of a parallel run (computed into slots), at the last rebuild.
  std::size_t boundary_pairs() const { return bnd_.size(); }
  // Threads resolved from SimulationOptions::threads (0 -> the core count).
  int threads() const { return threads_; }
  // Whether the general contact loop and the integrator run on threads_ threads.
  bool runs_parallel() const { return parallel_; }
  // Whether every grain has the same radius, mass and material (the pair
  // coefficients are then kept once, not per listed pair).
  bool identical_grains() const { return uniform_pairs_; }
  void advance_time() {
    ++step_;
    time_ = t_origin_ + static_cast<double>(step_) * opt_.dt_s;  // no drift from summing dt
  }

  // Forces and torques at the current (predicted) state and time t, gravity
  // included. Resolves the law variants once, then runs the monomorphic loop.
  void compute_forces(double t) {
    compute_forces(t, [](std::size_t, std::size_t, std::size_t) {});
  }
  // The same, then after_block(b, a, e) for every block b of grains [a, e)
  // once their forces and torques are final: for an integrator's update of
  // those grains. In a parallel run it is called inside the force loop's
  // region by the thread that summed the block, without a barrier: a block's
  // forces need only its own grains and the boundary slots, all computed
  // before, so another thread may already move its own grains. Otherwise
  // after the sanity check, block by block as an integrator's own loop
  // (for_each_block: threaded over the blocks in a parallel axial or chain
  // run, else once with (0, 0, n)). (In a parallel run of the general loop
  // the sanity check comes after the update, and still stops the run at this
  // step.)
  template <class AfterBlock>
  void compute_forces(double t, AfterBlock&& after_block) {
    for (std::size_t w = 0; w < walls_.size(); ++w) wall_kin_[w] = walls_[w].drive.at(t);
    if (chain_) {
      std::visit([this](const auto& nl) { chain_contact_loop(nl); }, normal_);
      check_sanity(t);
      for_each_block(*this, parallel_threads(), s_.n, after_block);
      return;
    }
    if (needs_rebuild()) rebuild_pairs();
    if (axial_) {
      std::visit([this](const auto& nl) { axial_contact_loop(nl); }, normal_);
    } else if (parallel_) {
      std::visit([&](const auto& nl, const auto& tl) { threaded_contact_loop(nl, tl, after_block); }, normal_,
                 tangential_);
      check_sanity(t, true);
      if (opt_.rebalance_every > 0 && ++steps_since_balance_ >= opt_.rebalance_every) rebalance();
      return;
    } else {
      std::visit([this](const auto& nl, const auto& tl) { contact_loop(nl, tl); }, normal_, tangential_);
    }
    check_sanity(t);
    for_each_block(*this, parallel_threads(), s_.n, after_block);
  }

  // --- observation ---------------------------------------------------------
  const State<D>& state() const { return s_; }
  std::size_t size() const { return s_.n; }
  double time() const { return time_; }
  std::int64_t step_count() const { return step_; }
  const SimulationOptions& options() const { return opt_; }
  const StartupReport& report() const { return report_; }
  const std::vector<Wall<D>>& walls() const { return walls_; }
  const std::vector<Material>& materials() const { return materials_; }
  const V& gravity() const { return gravity_; }
  const NormalLaw& normal_law() const { return normal_; }
  const TangentialLaw& tangential_law() const { return tangential_; }
  std::size_t contact_count() const { return contacts_; }
  double max_overlap_fraction_seen() const { return max_rel_overlap_; }

  // Height of wall w's surface along its normal: offset + s(t) [m].
  double wall_level(std::size_t w, double t) const { return walls_[w].offset_m + walls_[w].drive.at(t).position_m; }

  // Geometric overlap of grains i and j now: R_i + R_j - |x_i - x_j| [m] (negative: a gap).
  // (Axial mode: |dy|, which is what the norm gives bit for bit, sqrt(dy^2) = |dy|.)
  double overlap(std::size_t i, std::size_t j) const {
    if (axial_) {
      const std::size_t n = s_.n, up = D - 1;
      return s_.radius[i] + s_.radius[j] - std::abs(s_.pos[up * n + j] - s_.pos[up * n + i]);
    }
    return s_.radius[i] + s_.radius[j] - norm(s_.position(j) - s_.position(i));
  }
  // Overlap of grain i with wall w now [m].
  double wall_overlap(std::size_t i, std::size_t w) const {
    return s_.radius[i] - (dot(walls_[w].normal, s_.position(i)) - wall_level(w, time_));
  }
  // Normal force [N] between grains i and j now, by the active law (0 without overlap).
  double normal_force(std::size_t i, std::size_t j) const { return normal_force(i, j, pair_coefficients(i, j)); }
  // The same with the pair's coefficients known (observers that watch one pair every step).
  // In axial mode: the 1D geometry of the axial kernels (normal sign(d), exactly),
  // i.e. the force the kernel applies.
  double normal_force(std::size_t i, std::size_t j, const PairCoefficients& pc) const {
    if (axial_) {
      const std::size_t n = s_.n, up = D - 1;
      const double d = s_.pos[up * n + j] - s_.pos[up * n + i];
      const double xi = s_.radius[i] + s_.radius[j] - std::abs(d);
      if (xi <= 0.0) return 0.0;
      const double rate = (s_.vel[up * n + i] - s_.vel[up * n + j]) * std::copysign(1.0, d);
      return std::visit([&](const auto& law) { return law.force(pc, xi, rate); }, normal_);
    }
    const V d = s_.position(j) - s_.position(i);
    const double dist = norm(d);
    const double xi = s_.radius[i] + s_.radius[j] - dist;
    if (xi <= 0.0) return 0.0;
    const V n = d * (1.0 / dist);
    const double rate = dot(s_.velocity(i) - s_.velocity(j), n);
    return std::visit([&](const auto& law) { return law.force(pc, xi, rate); }, normal_);
  }

  // Normal force [N] between grain i and wall w now, by the active law.
  double wall_normal_force(std::size_t i, std::size_t w) const {
    const double xi = wall_overlap(i, w);
    if (xi <= 0.0) return 0.0;
    const double rate = -(dot(walls_[w].normal, s_.velocity(i)) - walls_[w].drive.at(time_).velocity_m_s);
    const PairCoefficients pc = wall_coefficients(i, w);
    return std::visit([&](const auto& law) { return law.force(pc, xi, rate); }, normal_);
  }

  double kinetic_energy() const {
    double e = 0.0;
    for (std::size_t i = 0; i < s_.n; ++i) {
      const V v = s_.velocity(i);
      const A w = s_.angular_velocity(i);
      e += 0.5 * s_.mass[i] * dot(v, v) + 0.5 * s_.inertia[i] * dot(w, w);
    }
    return e;
  }
  // Gravitational potential energy -sum m g . x [J] (zero at the origin).
  double potential_energy() const {
    double e = 0.0;
    for (std::size_t i = 0; i < s_.n; ++i) e -= s_.mass[i] * dot(gravity_, s_.position(i));
    return e;
  }
  // Elastic energy stored in all contacts now [J].
  double elastic_energy() const {
    return std::visit(
        [this](const auto& law) {
          double e = 0.0;
          for (std::size_t i = 0; i < s_.n; ++i) {
            for (std::size_t j = i + 1; j < s_.n; ++j) {
              const double xi = overlap(i, j);
              if (xi > 0.0) e += law.elastic_energy(pair_coefficients(i, j), xi);
            }
            for (std::size_t w = 0; w < walls_.size(); ++w) {
              const double xi = wall_overlap(i, w);
              if (xi > 0.0) e += law.elastic_energy(wall_coefficients(i, w), xi);
            }
          }
          return e;
        },
        normal_);
  }

  PairCoefficients pair_coefficients(std::size_t i, std::size_t j) const {
    const double r_eff = effective_radius(s_.radius[i], s_.radius[j]);
    return {hertz_prefactor(estar(s_.material[i], s_.material[j]), r_eff), effective_mass(s_.mass[i], s_.mass[j])};
  }
  PairCoefficients wall_coefficients(std::size_t i, std::size_t w) const {
    return {hertz_prefactor(estar(s_.material[i], walls_[w].material), s_.radius[i]), s_.mass[i]};
  }

 private:
  struct Pending {
    V pos, vel;
    A angvel;
    double radius, mass, inertia;
    int material;
  };

  double estar(int a, int b) const {
    return estar_[static_cast<std::size_t>(a) * materials_.size() + static_cast<std::size_t>(b)];
  }

  void require_initialized() const {
    if (!initialized_) throw ParameterError("run: call initialize() first");
  }

  void layout() {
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
    parallel_ = threads_ > 1 && n >= opt_.parallel_min_grains;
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
  StartupReport startup_report() const {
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
    std::visit(
        [&](const auto& law) {
          using L = std::decay_t<decltype(law)>;
          if constexpr (std::is_same_v<L, HertzBrilliantov>) {
            if (opt_.report_restitution)
              r.restitution = hertz_brilliantov_collision(best_pc.rho, best_pc.m_eff, law.dissipation_s, v,
                                                          law.clamp_attractive)
                                  .restitution;
          } else {
            r.restitution = law.restitution;  // exact unclamped; the clamp raises it slightly
          }
        },
        normal_);
    return r;
  }

  // Time scale of the dashpot, m_eff / c with c the damping coefficient at
  // the largest overlap of an elastic impact at speed v (Hertz: c = rho A_d
  // sqrt(xi_max), xi_max = (5/4)^(2/5) x0; linear: c = eta). An explicit step
  // much longer than it is unstable, whatever the contact time.
  double damping_time_estimate(const PairCoefficients& pc, double v) const {
    return std::visit(
        [&](const auto& law) {
          using L = std::decay_t<decltype(law)>;
          if constexpr (std::is_same_v<L, HertzBrilliantov>) {
            const double xi_max = elastic_max_overlap_scaled() * hertz_scales(pc.rho, pc.m_eff, v).length_m;
            const double c = pc.rho * law.dissipation_s * std::sqrt(xi_max);
            return c > 0.0 ? pc.m_eff / c : INFINITY;
          } else {
            const double eta = 2.0 * law.zeta * std::sqrt(pc.m_eff * law.stiffness_n_m);
            return eta > 0.0 ? pc.m_eff / eta : INFINITY;
          }
        },
        normal_);
  }

  double contact_time_estimate(const PairCoefficients& pc, double v) const {
    return std::visit(
        [&](const auto& law) {
          using L = std::decay_t<decltype(law)>;
          if constexpr (std::is_same_v<L, HertzBrilliantov>) {
            return elastic_contact_time_scaled() * hertz_scales(pc.rho, pc.m_eff, v).time_s;
          } else {
            const double w0 = std::sqrt(law.stiffness_n_m / pc.m_eff);
            return std::numbers::pi / (w0 * std::sqrt(1.0 - law.zeta * law.zeta));
          }
        },
        normal_);
  }

  // Rebuild when any grain, or any wall, moved more than skin/2 since the last
  // build: two grains (or a grain and a wall) then cannot have closed a gap
  // of skin unseen.
  bool needs_rebuild() {
    for (std::size_t w = 0; w < walls_.size(); ++w)
      if (std::abs(wall_kin_[w].position_m - wall_level_at_build_[w]) > 0.5 * skin_) return true;
    const double limit2 = 0.25 * skin_ * skin_;
    double worst = 0.0;  // the largest squared displacement: max is exact in any order
    if (moved_known_) {
      // Noted by the integrator's threads as they wrote these positions.
      moved_known_ = false;
      for (std::size_t t = 0; t < moved2_.size(); t += kLineDoubles) worst = std::max(worst, moved2_[t]);
    } else if (parallel_) {
      // Each thread reads its own block, whose lines it wrote in the
      // predictor: one core reading all of them would pull them across.
      const int nt = threads_;
#pragma omp parallel num_threads(nt) reduction(max : worst)
      for (int t = omp_get_thread_num(); t < nt; t += omp_get_num_threads())
        worst = std::max(worst, max_displacement2(part_[t], part_[t + 1]));
    } else {
      worst = max_displacement2(0, s_.n);
    }
    return worst > limit2;
  }
  // The largest squared displacement since the last build of grains [a, e) [m^2].
  // One loop over the grains, vectorized as a max reduction (max is exact in
  // any order: the same result as one running max). The components are summed
  // in the order x, y, z as before. Axial mode: the vertical component alone
  // (the others never move). The previous form, eight running maxima through a
  // lambda with a run-time first component, took 6.7 us per step of the 5184
  // bench bed inside the threaded loop's region (this one 3.5 us).
  double max_displacement2(std::size_t a, std::size_t e) const {
    const std::size_t n = s_.n;
    const double* __restrict p = s_.pos.data();
    const double* __restrict p0 = pos_at_build_.data();
    double w = 0.0;
    if (axial_) {
      const std::size_t up = (D - 1) * n;
#pragma omp simd reduction(max : w)
      for (std::size_t i = a; i < e; ++i) {
        const double dz = p[up + i] - p0[up + i];
        w = std::max(w, dz * dz);
      }
      return w;
    }
#pragma omp simd reduction(max : w)
    for (std::size_t i = a; i < e; ++i) {
      double d2 = 0.0;
      for (std::size_t d = 0; d < static_cast<std::size_t>(D); ++d) {
        const double dx = p[d * n + i] - p0[d * n + i];
        d2 += dx * dx;
      }
      w = std::max(w, d2);
    }
    return w;
  }

  void rebuild_pairs() {
    // A law with history: the old list and its displacements, carried over
    // to the pairs that are in both lists (carry_history).
    if (history_) {
      old_pairs_.swap(pairs_);
      old_pair_hist_.swap(pair_hist_);
      old_wall_cand_.swap(wall_cand_);
      old_wall_hist_.swap(wall_hist_);
      old_wall_cand_begin_ = wall_cand_begin_;  // same size: copies without allocating
    }
    ++rebuilds_;
    pairs_.clear();
    search_->build(s_.pos.data(), s_.radius.data(), s_.n, skin_, pairs_);
    // The pair coefficients (a sqrt and two divisions each) once per build, not per step.
    // Identical grains: one entry, the same function of the same inputs (so the same bits).
    if (pairs_.size() >= kSlotFlag) throw std::length_error("rebuild_pairs: 2^31 listed pairs or more");
    touching_.resize(pairs_.size());
    pair_coef_.resize(uniform_pairs_ ? 1 : pairs_.size());
    if (uniform_pairs_) pair_coef_[0] = pair_coefficients(0, 0);
    pair_inv_rmin_.resize(axial_ ? pairs_.size() : 0);  // the axial loop's; the others use inv_radius_
    for (std::size_t k = 0; k < pairs_.size(); ++k) {
      if (!uniform_pairs_) pair_coef_[k] = pair_coefficients(pairs_[k].i, pairs_[k].j);
      if (axial_) pair_inv_rmin_[k] = 1.0 / std::min(s_.radius[pairs_[k].i], s_.radius[pairs_[k].j]);
    }
    // Rows of the list by first grain (both searches list the pairs sorted by
    // (i, j)): grain i's pairs (i, j > i) are pair_row_[i] .. pair_row_[i + 1].
    {
      std::fill(pair_row_.begin(), pair_row_.end(), 0);
      std::uint32_t prev = 0;
      for (const Pair& p : pairs_) {
        if (p.i < prev || p.j <= p.i)
          throw std::logic_error("rebuild_pairs: the pair search must list pairs (i < j) sorted by i");
        prev = p.i;
        ++pair_row_[p.i + 1];
      }
      for (std::size_t i = 0; i < s_.n; ++i) pair_row_[i + 1] += pair_row_[i];
    }
    pos_at_build_ = s_.pos;  // same size: copies without allocating
    // Per wall, the grains within R + skin of it.
    wall_cand_.clear();
    const std::size_t n = s_.n;
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      wall_cand_begin_[w] = wall_cand_.size();
      const double level = walls_[w].offset_m + wall_kin_[w].position_m;
      wall_level_at_build_[w] = wall_kin_[w].position_m;
      for (std::size_t i = 0; i < n; ++i)
        if (dot(walls_[w].normal, s_.position(i)) - level < s_.radius[i] + skin_)
          wall_cand_.push_back(static_cast<std::uint32_t>(i));
    }
    wall_cand_begin_[walls_.size()] = wall_cand_.size();
    if (history_) carry_history();
    if (parallel_) build_parts();
  }

  // The tangential displacements of the new lists from the old ones: a pair
  // (i, j), or a grain near wall w, in both lists keeps its value, a new one
  // starts at 0. Both lists are sorted ((i, j); grains per wall), so one merge
  // each. A pair that left the list was more than the skin apart: not in
  // contact, its displacement was 0 already.
  void carry_history() {
    pair_hist_.assign(pairs_.size(), V{});
    const auto before = [](const Pair& a, const Pair& b) { return a.i != b.i ? a.i < b.i : a.j < b.j; };
    for (std::size_t k = 0, o = 0; k < pairs_.size() && o < old_pairs_.size(); ++k) {
      while (o < old_pairs_.size() && before(old_pairs_[o], pairs_[k])) ++o;
      if (o < old_pairs_.size() && old_pairs_[o] == pairs_[k]) pair_hist_[k] = old_pair_hist_[o];
    }
    wall_hist_.assign(wall_cand_.size(), V{});
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      std::size_t o = old_wall_cand_begin_[w];
      const std::size_t o1 = old_wall_cand_begin_[w + 1];
      for (std::size_t c = wall_cand_begin_[w]; c < wall_cand_begin_[w + 1]; ++c) {
        while (o < o1 && old_wall_cand_[o] < wall_cand_[c]) ++o;
        if (o < o1 && old_wall_cand_[o] == wall_cand_[c]) wall_hist_[c] = old_wall_hist_[o];
      }
    }
  }

  bool detect_axial() const {
    const std::size_t n = s_.n;
    for (int d = 0; d < D - 1; ++d)
      for (std::size_t i = 0; i < n; ++i)
        if (s_.pos[d * n + i] != s_.pos[d * n] || s_.vel[d * n + i] != 0.0) return false;
    for (double w : s_.angvel)
      if (w != 0.0) return false;
    for (const Wall<D>& w : walls_) {
      bool vertical_normal = true, horizontal_normal = w.normal[D - 1] == 0.0;
      for (int d = 0; d < D - 1; ++d) vertical_normal = vertical_normal && w.normal[d] == 0.0;
      if (vertical_normal) continue;  // a floor or plate: met along the axis
      if (!horizontal_normal || w.drive.kind() != DriveKind::none) return false;
      // A fixed side wall: the axis must stay at least R away from it.
      for (std::size_t i = 0; i < n; ++i)
        if (dot(w.normal, s_.position(i)) - w.offset_m < s_.radius[i]) return false;
    }
    return true;
  }

  // The contact loop of axial mode: contact_loop() on the vertical component,
  // in the same order, with the exact 1D geometry (distance |d|, normal
  // sign(d), no tangential projection) and without the lateral components,
  // rotation and side walls that stay exactly zero. It differs from the
  // general loop by round-off only (tests/unit_axial_test.cpp).
  template <class NL>
  void axial_contact_loop(const NL& nl) {
    const std::size_t n = s_.n;
    constexpr std::size_t up = D - 1;
    double* __restrict fy = s_.force.data() + up * n;
    const double* __restrict y = s_.pos.data() + up * n;
    const double* __restrict vy = s_.vel.data() + up * n;
    const double* __restrict r = s_.radius.data();
    const double g = gravity_[up];
    for (std::size_t i = 0; i < n; ++i) fy[i] = s_.mass[i] * g;
    std::size_t contacts = 0;
    double max_rel = 0.0;
    for (std::size_t k = 0; k < pairs_.size(); ++k) {
      const std::size_t i = pairs_[k].i, j = pairs_[k].j;
      // On a line the geometry is exact: distance |d|, normal sign(d).
      const double d = y[j] - y[i];
      const double dist = std::abs(d);
      const double xi = r[i] + r[j] - dist;
      if (xi <= 0.0) continue;
      const double nrm = std::copysign(1.0, d);
      const double rate = (vy[i] - vy[j]) * nrm;
      const double fn = nl.force(pair_coef(k), xi, rate);
      const double fi = -(nrm * fn);
      fy[i] += fi;
      fy[j] += -fi;
      ++contacts;
      max_rel = std::max(max_rel, xi * pair_inv_rmin_[k]);
    }
    axial_wall_loop(nl, contacts, max_rel);
    contacts_ = contacts;
    max_rel_overlap_ = max_rel;
  }

  // The walls of axial mode (floors and ceilings; side walls are never
  // touched), after the grain contacts, adding to contacts and max_rel.
  template <class NL>
  void axial_wall_loop(const NL& nl, std::size_t& contacts, double& max_rel) {
    const std::size_t n = s_.n;
    constexpr std::size_t up = D - 1;
    double* __restrict fy = s_.force.data() + up * n;
    const double* __restrict y = s_.pos.data() + up * n;
    const double* __restrict vy = s_.vel.data() + up * n;
    const double* __restrict r = s_.radius.data();
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      const Wall<D>& wall = walls_[w];
      const double ny = wall.normal[up];
      if (ny == 0.0) continue;  // side walls: never touched in axial mode
      const double level = wall.offset_m + wall_kin_[w].position_m;
      const double wall_vy = ny * wall_kin_[w].velocity_m_s;
      for (std::size_t c = wall_cand_begin_[w]; c < wall_cand_begin_[w + 1]; ++c) {
        const std::size_t i = wall_cand_[c];
        const double xi = r[i] - (ny * y[i] - level);
        if (xi <= 0.0) continue;
        const double nrm = -ny;
        const double rate = (vy[i] - wall_vy) * nrm;
        const double fn = nl.force(wall_coef_[w * n + i], xi, rate);
        fy[i] += -(nrm * fn);
        ++contacts;
        max_rel = std::max(max_rel, xi / r[i]);
      }
    }
  }

  // Chain mode: the grains numbered bottom to top with strictly increasing
  // heights (then they stay in that order: see engine/loops/chain.hpp).
  bool detect_chain() const {
    const double* y = s_.pos.data() + (D - 1) * s_.n;
    for (std::size_t i = 0; i + 1 < s_.n; ++i)
      if (!(y[i + 1] > y[i])) return false;
    return true;
  }

  // The chain's pair coefficients, and the walls' candidates: only the lowest
  // grain can reach a floor and only the highest a ceiling (any other would
  // have to overlap a neighbour by more than a radius first).
  void setup_chain() {
    const std::size_t n = s_.n;
    const std::size_t m = n > 0 ? n - 1 : 0;
    chain_rho_.resize(m);
    chain_m_eff_.resize(m);
    chain_inv_rmin_.resize(m);
    chain_fn_.assign(n + 1, 0.0);
    for (std::size_t k = 0; k + 1 < n; ++k) {
      const PairCoefficients pc = pair_coefficients(k, k + 1);
      chain_rho_[k] = pc.rho;
      chain_m_eff_[k] = pc.m_eff;
      chain_inv_rmin_[k] = 1.0 / std::min(s_.radius[k], s_.radius[k + 1]);
    }
    weight_.resize(n);
    for (std::size_t i = 0; i < n; ++i) weight_[i] = s_.mass[i] * gravity_[D - 1];
    wall_cand_.clear();
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      wall_cand_begin_[w] = wall_cand_.size();
      const double ny = walls_[w].normal[D - 1];
      if (n > 0 && ny > 0.0) wall_cand_.push_back(0);
      if (n > 0 && ny < 0.0) wall_cand_.push_back(static_cast<std::uint32_t>(n - 1));
    }
    wall_cand_begin_[walls_.size()] = wall_cand_.size();
  }

  template <class NL>
  void chain_contact_loop(const NL& nl) {
    const std::size_t n = s_.n;
    constexpr std::size_t up = D - 1;
    const ChainArrays a{s_.pos.data() + up * n, s_.vel.data() + up * n, s_.radius.data(), weight_.data(),
                        chain_rho_.data(),      chain_m_eff_.data(),    chain_inv_rmin_.data(),
                        chain_fn_.data(),       s_.force.data() + up * n, n};
    const ChainResult res = chain_forces(nl, a);
    std::size_t contacts = res.contacts;
    double max_rel = res.max_rel_overlap;
    axial_wall_loop(nl, contacts, max_rel);
    contacts_ = contacts;
    max_rel_overlap_ = max_rel;
    // The walls touch only grain 0 and grain n - 1 (their forces changed after the kernel).
    const double* fy = s_.force.data() + up * n;
    chain_finite_check_ = n > 0 ? res.finite_check + fy[0] + fy[n - 1] : 0.0;
  }

  // One listed grain-grain pair k: false without overlap, else the force on i
  // (on j: its opposite), the torques on i and j, and xi / min(R_i, R_j).
  // n points from i to j; the force on i is -F_n n + F_t, F_n by the normal
  // law [N], F_t by the tangential law [N] from the contact-point velocity
  // (docs/model.md section 2; the same lines for D = 2 and 3).
  // A law with history (cundall_strack) keeps the pair's tangential
  // displacement in pair_hist_[k]: advanced here, reset to 0 without contact.
  template <class NL, class TL>
  [[gnu::always_inline]] bool pair_contact(std::size_t k, std::size_t i, std::size_t j, const NL& nl, const TL& tl,
                                           V& fi, A& ti, A& tj, double& rel) {
    if (!pair_touching(i, j)) {
      if constexpr (TL::kHistory) pair_hist_[k] = V{};
      return false;
    }
    pair_force(k, i, j, nl, tl, fi, ti, tj, rel);
    return true;
  }
  // Whether grains i and j overlap: |x_j - x_i| < R_i + R_j.
  [[gnu::always_inline]] bool pair_touching(std::size_t i, std::size_t j) const {
    const V d = s_.position(j) - s_.position(i);
    const double reach = s_.radius[i] + s_.radius[j];
    return dot(d, d) < reach * reach;
  }
  // pair_contact's force of a pair known to overlap (pair_touching).
  template <class NL, class TL>
  [[gnu::always_inline]] void pair_force(std::size_t k, std::size_t i, std::size_t j, const NL& nl, const TL& tl,
                                         V& fi, A& ti, A& tj, double& rel) {
    const V d = s_.position(j) - s_.position(i);
    const double dist2 = dot(d, d);
    const double reach = s_.radius[i] + s_.radius[j];
    const double dist = std::sqrt(dist2);
    const double xi = reach - dist;  // overlap [m]
    const double inv_dist = dist * (1.0 / dist2);  // 1/|d|: the division runs beside the root
    const V nrm = d * inv_dist;
    const V vi = s_.velocity(i), vj = s_.velocity(j);
    const A wi = s_.angular_velocity(i), wj = s_.angular_velocity(j);
    const V vrel = vi - vj;  // of i relative to j [m/s]
    // dxi/dt = v_rel . n [m/s], as (v_rel . d) / |d|: the dot product need not
    // wait for the square root and the division (a shorter dependency chain).
    const double rate = dot(vrel, d) * inv_dist;
    const double fn = nl.force(pair_coef(k), xi, rate);
    // Contact-point velocity of i relative to j: lever +R_i n on i, -R_j n on j;
    // its tangential part v_t = v_c - (v_c . n) n sets the direction of F_t.
    // w_i x (R_i n) + w_j x (R_j n) = ((R_i w_i + R_j w_j) x d) / |d|: one cross
    // product, with d so that it need not wait for 1/|d|; it is perpendicular
    // to n, so v_c . n = v_rel . n = dxi/dt.
    const double ri = s_.radius[i], rj = s_.radius[j];
    const V vc = vrel + cross(wi * ri + wj * rj, d) * inv_dist;
    const V vt = vc - nrm * rate;
    V ft;  // capped by mu max(F_n, 0)
    if constexpr (TL::kHistory)
      ft = tl.template force<D>(vt, std::max(fn, 0.0), nrm, nl.stiffness(pair_coef(k), xi), hist_dt_, pair_hist_[k]);
    else
      ft = tl.template force<D>(vt, std::max(fn, 0.0));
    fi = ft - nrm * fn;
    // (R_i n) x F_t on i and (-R_j n) x (-F_t) on j [N m]: both R (n x F_t).
    const A nxf = torque(nrm, ft);
    ti = nxf * ri;
    tj = nxf * rj;
    rel = xi * std::max(inv_radius_[i], inv_radius_[j]);  // = xi / min(R_i, R_j), bit for bit
  }

  // Grain i against wall w: false without overlap, else the force and torque
  // on the grain and xi / R. The wall's normal m points into the grains; the
  // contact normal from grain to wall is -m; the wall moves along m only.
  // Candidate c of the wall lists (wall_cand_[c] = i) holds the history.
  template <class NL, class TL>
  [[gnu::always_inline]] bool wall_contact(std::size_t w, std::size_t c, std::size_t i, const NL& nl, const TL& tl,
                                           double level, const V& wall_vel, V& f, A& t, double& rel) {
    const Wall<D>& wall = walls_[w];
    const V x = s_.position(i);
    const double xi = s_.radius[i] - (dot(wall.normal, x) - level);
    if (xi <= 0.0) {
      if constexpr (TL::kHistory) wall_hist_[c] = V{};
      return false;
    }
    const V nrm = -wall.normal;
    const V vrel = s_.velocity(i) - wall_vel;
    const double rate = dot(vrel, nrm);
    const double fn = nl.force(wall_coef_[w * s_.n + i], xi, rate);
    const V vc = vrel + cross(s_.angular_velocity(i), nrm * s_.radius[i]);
    const V vt = vc - nrm * rate;  // the rotational part is perpendicular to n
    V ft;
    if constexpr (TL::kHistory)
      ft = tl.template force<D>(vt, std::max(fn, 0.0), nrm, nl.stiffness(wall_coef_[w * s_.n + i], xi), hist_dt_,
                                wall_hist_[c]);
    else
      ft = tl.template force<D>(vt, std::max(fn, 0.0));
    f = ft - nrm * fn;
    t = torque(nrm * s_.radius[i], ft);
    rel = xi / s_.radius[i];
    return true;
  }

  template <class NL, class TL>
  void contact_loop(const NL& nl, const TL& tl) {
    std::size_t contacts = 0;
    double max_rel = 0.0;
    block_forces(nl, tl, kSerial, 0, s_.n, 0, contacts, max_rel);
    for (std::size_t w = 0; w < walls_.size(); ++w)
      block_walls(nl, tl, w, wall_cand_begin_[w], wall_cand_begin_[w + 1], contacts, max_rel);
    contacts_ = contacts;
    max_rel_overlap_ = max_rel;
  }

  // The grain-grain forces of the block of grains [a, e): gravity, then the
  // pairs in list order, in two passes.
  // 1. Which listed pairs overlap, in list order, into touching_ (the
  //    block's pairs' own range of it): every index is written and the count
  //    advances only over those that touch, so there is no branch on the
  //    outcome. (As a branch in the force loop, the test made the cost per
  //    grain grow with N: 55 ns per particle-step on the 5184 bench bed, 82 on
  //    the 20 000 one; the predictor can apparently learn the sequence of
  //    outcomes, which repeats from step to step, only on a small bed.
  //    docs/model.md, Threads.)
  // 2. The force of each touching pair, added to i and (negated) to j in
  //    memory, in list order: grain i's terms come after everything it
  //    received from pairs (h, i), h < i, the same additions in the same
  //    order as the serial loop.
  // A pair whose j lies beyond the block (threaded loop only) was computed
  // into boundary slot `cursor` (the next one, in list order): it enters pass
  // 2 as that slot (flagged, if it touched), from which i takes its share;
  // j's block added j's before. `block` is the block's index t in part_
  // (kSerial for the serial loop: no boundary pairs).
  static constexpr std::size_t kSerial = static_cast<std::size_t>(-1);
  static constexpr std::uint32_t kSlotFlag = std::uint32_t{1} << 31;  // touching_: a boundary slot
  template <class NL, class TL>
  [[gnu::always_inline]] void block_forces(const NL& nl, const TL& tl, std::size_t block, std::size_t a, std::size_t e,
                                           std::size_t cursor, std::size_t& contacts, double& max_rel) {
    const std::size_t n = s_.n;
    for (int d = 0; d < D; ++d)
      for (std::size_t i = a; i < e; ++i) s_.force[d * n + i] = s_.mass[i] * gravity_[d];
    for (int d = 0; d < kR; ++d)
      for (std::size_t i = a; i < e; ++i) s_.torque[d * n + i] = 0.0;
    if (block != kSerial) add_incoming(block);
    const std::size_t k0 = pair_row_[a], k1 = pair_row_[e];
    std::uint32_t* const hit = touching_.data() + k0;
    std::size_t m = 0;
    for (std::size_t k = k0; k < k1; ++k) {
      const std::size_t i = pairs_[k].i, j = pairs_[k].j;
      if (j >= e) {  // a boundary pair: computed into its slot (rare; the same pairs at every step)
        const std::size_t b = cursor++;
        hit[m] = static_cast<std::uint32_t>(b) | kSlotFlag;
        m += bnd_hit_[b];
        continue;
      }
      const bool touch = pair_touching(i, j);
      if constexpr (TL::kHistory)
        if (!touch) pair_hist_[k] = V{};
      hit[m] = static_cast<std::uint32_t>(k);
      m += touch;
    }
    for (std::size_t c = 0; c < m; ++c) {
      const std::uint32_t u = hit[c];
      if (u & kSlotFlag) {
        const std::size_t b = u & ~kSlotFlag, i = pairs_[bnd_[b]].i;
        const double* o = bnd_out_.data() + b * kPairSlot;
        for (int d = 0; d < D; ++d) s_.force[d * n + i] += o[d];
        for (int d = 0; d < kR; ++d) s_.torque[d * n + i] += o[D + d];
        continue;
      }
      const std::size_t i = pairs_[u].i, j = pairs_[u].j;
      V fi;
      A ti, tj;
      double rel;
      pair_force(u, i, j, nl, tl, fi, ti, tj, rel);
      add_force(i, fi);
      add_force(j, -fi);
      add_torque(i, ti);
      add_torque(j, tj);
      ++contacts;
      max_rel = std::max(max_rel, rel);
    }
  }

  // The boundary pairs whose j lies in block t, in list order: j's share
  // (-F on j, its torque), before any of the block's own pairs.
  void add_incoming(std::size_t t) {
    for (std::size_t c = incoming_begin_[t]; c < incoming_begin_[t + 1]; ++c) {
      const std::size_t b = incoming_[c];
      if (!bnd_hit_[b]) continue;
      const std::size_t j = pairs_[bnd_[b]].j;
      const double* o = bnd_out_.data() + b * kPairSlot;
      for (int d = 0; d < D; ++d) s_.force[d * s_.n + j] += -o[d];
      for (int d = 0; d < kR; ++d) s_.torque[d * s_.n + j] += o[D + kR + d];
    }
  }

  // Wall w against its candidates c0 .. c1 (ascending grains), after the pairs.
  template <class NL, class TL>
  [[gnu::always_inline]] void block_walls(const NL& nl, const TL& tl, std::size_t w, std::size_t c0, std::size_t c1,
                                          std::size_t& contacts, double& max_rel) {
    const double level = walls_[w].offset_m + wall_kin_[w].position_m;
    const V wall_vel = walls_[w].normal * wall_kin_[w].velocity_m_s;
    for (std::size_t c = c0; c < c1; ++c) {
      const std::size_t i = wall_cand_[c];
      V f;
      A t;
      double rel;
      if (!wall_contact(w, c, i, nl, tl, level, wall_vel, f, t, rel)) continue;
      add_force(i, f);
      add_torque(i, t);
      ++contacts;
      max_rel = std::max(max_rel, rel);
    }
  }

  // The threaded loop (2+ threads, from SimulationOptions::parallel_min_grains
  // grains on). The grains are split into one block of consecutive indices
  // per thread (part_, balanced by estimated work at every rebuild); a block
  // owns its grains' forces and torques and no other thread writes them.
  // 1. the boundary pairs (i and j in different blocks, a small fraction when
  //    the numbering follows space) are computed into their slots, in
  //    parallel over the pairs;
  // 2. every block, in parallel: gravity, the boundary slots of its grains as
  //    j (in list order: they come from earlier blocks, before all of the
  //    block's own pairs), then its rows as in the serial loop (taking the
  //    slots of its boundary pairs as i), then its grains' wall contacts in
  //    wall order, then after_block (the integrator's update of the block:
  //    no other block reads its grains after step 1).
  // Every grain's force is thus the serial loop's sum in the serial loop's
  // order: the same bits for any thread count (tests/unit_threads_test.cpp).
  // The contact count and the largest overlap are reduced by + on integers
  // and max, both exact. One barrier a step inside the region.
  template <class NL, class TL, class AfterBlock>
  void threaded_contact_loop(const NL& nl, const TL& tl, AfterBlock& after_block) {
    const std::size_t nb = bnd_.size(), nw = walls_.size();
    const int nt = threads_;
    std::size_t contacts = 0;
    double max_rel = 0.0, finite = 0.0;
#pragma omp parallel num_threads(nt) reduction(+ : contacts, finite) reduction(max : max_rel)
    {
#pragma omp for schedule(static)
      for (std::size_t b = 0; b < nb; ++b) {
        V fi;
        A ti, tj;
        double rel;
        const std::size_t k = bnd_[b];
        const bool hit = pair_contact(k, pairs_[k].i, pairs_[k].j, nl, tl, fi, ti, tj, rel);
        bnd_hit_[b] = hit;
        if (!hit) continue;
        double* o = bnd_out_.data() + b * kPairSlot;
        for (int d = 0; d < D; ++d) o[d] = fi[d];
        for (int d = 0; d < kR; ++d) o[D + d] = ti[d], o[D + kR + d] = tj[d];
        ++contacts;
        max_rel = std::max(max_rel, rel);
      }
      // (the barrier of the omp for: every slot is written)
      for (int t = omp_get_thread_num(); t < nt; t += omp_get_num_threads()) {
        const double t0 = omp_get_wtime();
        const std::size_t a = part_[t], e = part_[t + 1];
        block_forces(nl, tl, static_cast<std::size_t>(t), a, e, part_bnd_[t], contacts, max_rel);
        for (std::size_t w = 0; w < nw; ++w) {
          const std::size_t* wp = wall_part_.data() + w * (static_cast<std::size_t>(nt) + 1);
          block_walls(nl, tl, w, wp[t], wp[t + 1], contacts, max_rel);
        }
        finite += finite_sum(0, a, e);
        after_block(static_cast<std::size_t>(t), a, e);
        block_time_s_[static_cast<std::size_t>(t) * kLineDoubles] += omp_get_wtime() - t0;
      }
    }
    contacts_ = contacts;
    max_rel_overlap_ = max_rel;
    threaded_finite_check_ = finite;
  }

  // The blocks cut again by measured speed (SimulationOptions::rebalance_every):
  // block t did share_[t] of the estimated work in block_time_s_[t] seconds,
  // so its thread's speed is share / time; the new shares are the speeds
  // normalized, half-way from the old ones (timings are noisy), each at least
  // 1 / (4 threads). The blocks are cut again only when a share moved by more
  // than 1 % of the work. Only the speed depends on it: every grain's force
  // is the serial sum whatever the cut.
  void rebalance() {
    steps_since_balance_ = 0;
    const std::size_t nt = static_cast<std::size_t>(threads_);
    double total = 0.0;
    bool timed = true;
    for (std::size_t t = 0; t < nt; ++t) {
      const double time = block_time_s_[t * kLineDoubles];
      timed = timed && time > 0.0;
      speed_[t] = time > 0.0 ? share_[t] / time : 0.0;
      total += speed_[t];
    }
    for (std::size_t t = 0; t < nt; ++t) block_time_s_[t * kLineDoubles] = 0.0;
    if (!timed || !(total > 0.0)) return;
    const double floor_share = 0.25 / static_cast<double>(nt);
    double sum = 0.0, moved = 0.0;
    for (std::size_t t = 0; t < nt; ++t) {
      speed_[t] = std::max(floor_share, 0.5 * (share_[t] + speed_[t] / total));
      sum += speed_[t];
    }
    for (std::size_t t = 0; t < nt; ++t) {
      speed_[t] /= sum;
      moved = std::max(moved, std::abs(speed_[t] - share_[t]));
    }
    if (moved <= 0.01) return;
    set_block_shares(speed_);
  }

  // The sum of the forces and positions of grains [a, e), components d0 ..
  // D-1: NaN or inf if any is (check_sanity; the threaded loop, per block;
  // only whether it is finite is used, so the order does not matter). Eight
  // running sums in four two-lane vectors, written as such (GNU vector
  // extension): one sum is a chain of dependent additions, and the same eight
  // sums as an array of doubles, left to the vectorizer, took 2.5 us per step
  // of the 5184 bench bed in the serial loop but 8 us inside the threaded
  // loop's region (these take 2.5 us in both).
  double finite_sum(std::size_t d0, std::size_t a, std::size_t e) const {
    using V2 = double __attribute__((vector_size(16)));
    const auto load = [](const double* p) {
      V2 v;
      std::memcpy(&v, p, sizeof v);
      return v;
    };
    const std::size_t n = s_.n;
    V2 acc[4] = {};
    double tail = 0.0;
    for (std::size_t d = d0; d < static_cast<std::size_t>(D); ++d) {
      const double* __restrict f = s_.force.data() + d * n;
      const double* __restrict x = s_.pos.data() + d * n;
      std::size_t i = a;
      for (; i + 8 <= e; i += 8)
        for (std::size_t l = 0; l < 4; ++l) acc[l] += load(f + i + 2 * l) + load(x + i + 2 * l);
      for (; i < e; ++i) tail += f[i] + x[i];
    }
    const V2 s = (acc[0] + acc[1]) + (acc[2] + acc[3]);
    return s[0] + s[1] + tail;
  }

  bool pair_touches(std::size_t k) const {
    const std::size_t i = pairs_[k].i, j = pairs_[k].j;
    const V d = s_.position(j) - s_.position(i);
    const double reach = s_.radius[i] + s_.radius[j];
    return dot(d, d) < reach * reach;
  }

  // The block of grain g: the last t with part_[t] <= g (an empty block
  // shares its start with the next one, which is the one returned).
  std::size_t block_of(std::size_t g) const {
    return static_cast<std::size_t>(std::upper_bound(part_.begin(), part_.end(), g) - part_.begin()) - 1;
  }

  // The blocks of the threaded loop, at every rebuild: part_[t] .. part_[t+1]
  // are thread t's grains, cut where the running estimate of the work
  // (row_cost_, a prefix sum over the grains) passes t / threads of the total; then the boundary pairs, their slots,
  // each block's first boundary pair as i (part_bnd_) and its boundary pairs
  // as j (incoming_), and each wall's candidates per block (wall_part_).
  void build_parts() {
    const std::size_t n = s_.n, nt = static_cast<std::size_t>(threads_);
    // The cost of a grain's row, in units of one contact: a pair in contact
    // now 1, a listed pair without contact 0.2 (its distance test only), the
    // grain itself 0.5 (gravity, the row). Only the speed depends on it.
    row_cost_[0] = 0.0;
    for (std::size_t g = 0; g < n; ++g) {
      double c = 0.5;
      for (std::size_t k = pair_row_[g]; k < pair_row_[g + 1]; ++k) c += pair_touches(k) ? 1.0 : 0.2;
      row_cost_[g + 1] = row_cost_[g] + c;
    }
    part_[0] = 0;
    double cut = 0.0;  // the shares of the blocks before block t
    for (std::size_t t = 1; t < nt; ++t) {
      cut += share_[t - 1];
      const double target = row_cost_[n] * cut;
      part_[t] = static_cast<std::size_t>(std::lower_bound(row_cost_.begin(), row_cost_.end(), target) -
                                          row_cost_.begin());
      part_[t] = std::max(part_[t - 1], std::min(part_[t], n));
    }
    part_[nt] = n;
    bnd_.clear();
    for (std::size_t t = 0; t < nt; ++t) {
      part_bnd_[t] = bnd_.size();
      for (std::size_t k = pair_row_[part_[t]]; k < pair_row_[part_[t + 1]]; ++k)
        if (pairs_[k].j >= part_[t + 1]) bnd_.push_back(static_cast<std::uint32_t>(k));
    }
    part_bnd_[nt] = bnd_.size();
    bnd_out_.resize(bnd_.size() * kPairSlot);
    bnd_hit_.resize(bnd_.size());
    // Incoming: grouped by j's block, in list order within each group.
    std::fill(incoming_begin_.begin(), incoming_begin_.end(), 0);
    for (const std::uint32_t k : bnd_) ++incoming_begin_[block_of(pairs_[k].j) + 1];
    for (std::size_t t = 0; t < nt; ++t) incoming_begin_[t + 1] += incoming_begin_[t];
    incoming_fill_.assign(incoming_begin_.begin(), incoming_begin_.end() - 1);
    incoming_.resize(bnd_.size());
    for (std::size_t b = 0; b < bnd_.size(); ++b)
      incoming_[incoming_fill_[block_of(pairs_[bnd_[b]].j)]++] = static_cast<std::uint32_t>(b);
    // Each wall's candidates (ascending grains) cut at the block borders.
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      const auto first = wall_cand_.begin() + static_cast<std::ptrdiff_t>(wall_cand_begin_[w]);
      const auto last = wall_cand_.begin() + static_cast<std::ptrdiff_t>(wall_cand_begin_[w + 1]);
      std::size_t* wp = wall_part_.data() + w * (nt + 1);
      for (std::size_t t = 0; t <= nt; ++t)
        wp[t] = static_cast<std::size_t>(
            std::lower_bound(first, last, static_cast<std::uint32_t>(std::min(part_[t], n))) - wall_cand_.begin());
      wp[nt] = wall_cand_begin_[w + 1];
    }
  }

  void add_force(std::size_t i, const V& f) {
    for (int d = 0; d < D; ++d) s_.force[d * s_.n + i] += f[d];
  }
  void add_torque(std::size_t i, const A& t) {
    for (int d = 0; d < kR; ++d) s_.torque[d * s_.n + i] += t[d];
  }

  // NaN anywhere, or an overlap far outside the contact law's validity, stops
  // the run with a diagnostic instead of producing garbage.
  // threaded: the threaded loop summed each block's forces and positions
  // into threaded_finite_check_ (finite_sum, each thread its own, as for
  // needs_rebuild).
  void check_sanity(double t, bool threaded = false) const {
    double sum = chain_finite_check_;  // NaN or inf if any term is: the order of the sum does not matter
    if (threaded) {
      sum = threaded_finite_check_;
    } else if (!chain_) {
      sum = finite_sum(first_moving_component(), 0, s_.n);
    }
    if (!std::isfinite(sum)) {
      std::size_t bad = 0;
      for (std::size_t k = 0; k < s_.pos.size(); ++k)
        if (!std::isfinite(s_.pos[k]) || !std::isfinite(s_.force[k])) {
          bad = k % s_.n;
          break;
        }
      throw SimulationError(fmt::format(
          "non-finite position or force at t = {:.9g} s (step {}), grain {}: the time step {:g} s is probably "
          "too large for the contacts, or an input is not finite",
          t, step_, bad, opt_.dt_s));
    }
    if (max_rel_overlap_ > opt_.max_overlap_fraction)
      throw SimulationError(fmt::format(
          "runaway overlap at t = {:.9g} s (step {}): {:.3g} x the grain radius exceeds the limit {:g}; the "
          "contact law is far outside its range (grains passing through each other?). Reduce dt_s = {:g} s or "
          "check the impact speeds",
          t, step_, max_rel_overlap_, opt_.max_overlap_fraction, opt_.dt_s));
  }

  SimulationOptions opt_;
  std::vector<Material> materials_;
  std::vector<double> estar_;
  NormalLaw normal_;
  TangentialLaw tangential_;
  Integrator integrator_;
  std::unique_ptr<PairSearch<D>> search_;
  V gravity_{};

  std::vector<Pending> pending_;
  std::vector<Wall<D>> walls_;
  std::vector<Kinematics> wall_kin_;
  State<D> s_;
  std::vector<Pair> pairs_;
  std::vector<PairCoefficients> pair_coef_;  // parallel to pairs_, or one entry for identical grains
  bool uniform_pairs_ = false;               // every grain has the same radius, mass and material
  std::size_t coef_mask_ = ~std::size_t{0};  // pair_coef(k) = pair_coef_[k & coef_mask_]: 0 for identical grains
  const PairCoefficients& pair_coef(std::size_t k) const { return pair_coef_[k & coef_mask_]; }
  std::vector<double> pair_inv_rmin_;        // 1 / min(R_i, R_j), parallel to pairs_ (axial mode)
  std::vector<double> inv_radius_;           // 1 / R_i per grain [1/m]
  std::vector<PairCoefficients> wall_coef_;  // [w * n + i]
  std::vector<std::uint32_t> wall_cand_;      // grains near wall w: [wall_cand_begin_[w], wall_cand_begin_[w+1])
  std::vector<std::size_t> wall_cand_begin_;
  std::vector<double> wall_level_at_build_;   // drive displacement of each wall at the last build
  std::vector<double> pos_at_build_;
  // A tangential law with history (cundall_strack): the displacement of every
  // listed pair and wall candidate [m], and the old lists at a rebuild.
  bool history_ = false;
  double hist_dt_ = 0.0;  // the step the displacements advance by at a force evaluation [s]
  std::vector<V> pair_hist_, old_pair_hist_, wall_hist_, old_wall_hist_;
  std::vector<Pair> old_pairs_;
  std::vector<std::uint32_t> old_wall_cand_;
  std::vector<std::size_t> old_wall_cand_begin_;
  std::vector<std::size_t> pair_row_;  // n + 1: grain i's pairs are pair_row_[i] .. pair_row_[i + 1]
  std::vector<std::uint32_t> touching_;  // parallel to pairs_: block_forces' touching pairs, per block
  std::int64_t rebuilds_ = 0;            // builds of the pair list (rebuild_count)
  // The threaded loop (threaded_contact_loop), rebuilt with the list.
  static constexpr std::size_t kPairSlot = D + 2 * kR;  // force on i, torque on i, torque on j
  std::vector<std::size_t> part_;            // threads + 1: the blocks of grains
  std::vector<double> row_cost_;             // n + 1: prefix sum of the estimated work per grain (build_parts)
  std::vector<std::uint32_t> bnd_;           // the boundary pairs (list indices, ascending)
  std::vector<std::size_t> part_bnd_;        // threads + 1: block t's boundary pairs as i start here in bnd_
  std::vector<double> bnd_out_;              // [b * kPairSlot + ...]: their forces and torques
  std::vector<std::uint8_t> bnd_hit_;        // whether boundary pair b is in contact
  std::vector<std::uint32_t> incoming_;      // slots b grouped by j's block, ascending within a block
  std::vector<std::size_t> incoming_begin_;  // threads + 1
  std::vector<std::size_t> incoming_fill_;   // threads, scratch of the build
  std::vector<std::size_t> wall_part_;       // [w * (threads + 1) + t]: wall w's candidates of block t start here
  int threads_ = 1;
  bool parallel_ = false;
  // Values each thread writes every step sit one cache line apart: element
  // t * kLineDoubles is block t's.
  static constexpr std::size_t kLineDoubles = 64 / sizeof(double);
  std::vector<double> moved2_;  // each block's largest squared displacement (positions_written)
  // Measured load balance (rebalance): block t's share of the estimated work,
  // its block time since the last rebalance [s], and scratch.
  std::vector<double> share_, speed_, block_time_s_;
  int steps_since_balance_ = 0;
  bool moved_known_ = false;    // moved2_ holds the positions the next force evaluation sees
  double max_radius_ = 0, skin_ = 0;

  bool initialized_ = false;
  bool axial_ = false;
  bool chain_ = false;
  std::vector<double> chain_rho_, chain_m_eff_, chain_inv_rmin_;  // chain mode: pair (k, k+1)
  std::vector<double> chain_fn_, weight_;
  double chain_finite_check_ = 0.0;  // chain mode: the kernel's sum for check_sanity
  double threaded_finite_check_ = 0.0;  // the threaded loop's sum for check_sanity
  double time_ = 0.0, t_origin_ = 0.0;
  std::int64_t step_ = 0;
  std::size_t contacts_ = 0;
  double max_rel_overlap_ = 0.0;
  StartupReport report_{};
};

}  // namespace shakedem
