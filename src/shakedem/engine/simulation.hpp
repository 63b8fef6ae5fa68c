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
#include "shakedem/base/checkpoint.hpp"
#include "shakedem/base/error.hpp"
#include "shakedem/engine/state.hpp"
#include "shakedem/engine/loops/thread_governor.hpp"
#include "shakedem/base/vec.hpp"
#include "shakedem/engine/loops/chain.hpp"
#include "shakedem/engine/loops/pair_kernel.hpp"
#include "shakedem/engine/neighbor/pair_search.hpp"
#include "shakedem/engine/neighbor/pair_search_choice.hpp"
#include "shakedem/geometry/wall.hpp"
#include "shakedem/engine/integrate/gear5.hpp"
#include "shakedem/engine/integrate/step_target.hpp"
#include "shakedem/engine/integrate/velocity_verlet.hpp"
#include "shakedem/engine/options.hpp"
#include "shakedem/engine/steps.hpp"

namespace shakedem {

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
        search_(make_pair_search<D>(opt_.pair_search)),
        kernel_isa_(kernel_isa_from(opt_.kernel_isa)) {
    require_positive("dt_s", opt_.dt_s, "s");
    require_finite("gravity_m_s2", opt_.gravity_m_s2, "m/s^2");
    require_positive("typical_speed_m_s", opt_.typical_speed_m_s, "m/s");
    require_open_range("max_dt_fraction", opt_.max_dt_fraction, "", 0.0, 1.0);
    require_open_range("max_overlap_fraction", opt_.max_overlap_fraction, "", 0.0, 1.0);
    require_positive("skin_fraction", opt_.skin_fraction, "");
    require_non_negative("drag_per_s", opt_.drag_per_s, "1/s");
    if (!(opt_.drag_per_s * opt_.dt_s <= opt_.max_dt_fraction))
      parameter_fail("drag_per_s", opt_.drag_per_s, "1/s",
                     fmt::format("times dt_s = {:g} s must be <= {:g}", opt_.dt_s, opt_.max_dt_fraction));
    require_finite("drag_from_s", opt_.drag_from_s, "s");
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
    const double mass = sphere_mass(radius_m, materials_[static_cast<std::size_t>(material)].density_kg_m3);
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
    check_time_step();
    for (std::size_t w = 0; w < walls_.size(); ++w) wall_kin_[w] = walls_[w].drive.at(time_);
    axial_ = opt_.axial_fast_path && opt_.drag_per_s == 0.0 && detect_axial();  // the 1D kernels have no drag
    rebuild_pairs();
    chain_ = axial_ && opt_.chain_fast_path && detect_chain();
    if (chain_) setup_chain();
    hist_dt_ = 0.0;  // the forces at t0: no tangential displacement has built up yet
    compute_forces(time_);
    hist_dt_ = opt_.dt_s;
    std::visit(
        [this](auto& integ) {
          StepView view(*this);
          integ.initialize(view);
        },
        integrator_);
    initialized_ = true;
    return report_;
  }

  // Writes everything the next step reads, between two steps
  // (engine/checkpoint.hpp; docs/checkpoint.md lists the records).
  void save(CheckpointWriter& w) const;
  // Instead of initialize(): continues the run that save() wrote, to the
  // same bits as if it had never stopped. The grains and walls must be added
  // as they were (the same scenario); a checkpoint of another system is a
  // ParameterError naming the record that differs.
  StartupReport resume(const CheckpointReader& r);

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
          StepView view(*this);  // all the integrator sees
          while (k < steps) {
            const bool observed = k + 1 == steps || (step_ + 1) % every == 0;
            integ.step(view, observed);
            ++k;
            if (observed && !after_step(static_cast<const Simulation&>(*this))) break;
          }
          return k;
        },
        integrator_);
  }

  // Steps that cover `duration_s`: ceil(duration / dt), ignoring the rounding
  // of the division (0.05 s / 1e-6 s is 50000 steps, not 50001).
  // A duration that is negative, not finite, or more than kMaxRunSteps steps
  // long is a ParameterError.
  std::int64_t steps_for(double duration_s) const {
    const std::int64_t steps = steps_in(duration_s, opt_.dt_s);
    if (steps < 0 || steps > kMaxRunSteps)
      throw ParameterError(fmt::format("duration = {:g} s at dt = {:g} s is {:g} steps; allowed: a finite duration "
                                       ">= 0 of at most 10^12 steps",
                                       duration_s, opt_.dt_s, duration_s / opt_.dt_s));
    return steps;
  }

  // The steps from now to the end of a run of `duration_s` from t_origin
  // (resumed runs: what is left after the checkpoint); a duration that ends
  // before now is a ParameterError naming `key` (the user's option) and now.
  std::int64_t steps_until(double duration_s, std::string_view key) const {
    const std::int64_t total = steps_for(duration_s);
    if (total < step_)
      parameter_fail(key, duration_s, "s", fmt::format("must be >= the checkpoint's time {:g} s", time_));
    return total - step_;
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
  void set_block_shares(const std::vector<double>& shares);
  // Each block's share of the estimated work now (one per thread; empty
  // when the run is not parallel): 1 / threads until rebalance moves them.
  const std::vector<double>& block_shares() const { return share_; }
  // Pairs between two blocks of a parallel run (computed into slots), at the last rebuild.
  std::size_t boundary_pairs() const { return bnd_.size(); }
  // Threads resolved from SimulationOptions::threads (0 -> the core count).
  int threads() const { return threads_; }
  // Whether the general contact loop and the integrator are set up to run on
  // threads_ threads (from parallel_min_grains grains on, with 2+ threads).
  bool runs_parallel() const { return can_thread_; }
  // Whether they use them now (SimulationOptions::adaptive_threads may have
  // fallen back to one: engine/loops/thread_governor.hpp).
  bool threads_in_use() const { return parallel_; }
  const ThreadGovernor& thread_governor() const { return governor_; }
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
    drag_ = t >= opt_.drag_from_s ? opt_.drag_per_s : 0.0;
    if (chain_) {
      std::visit([this](const auto& nl) { chain_contact_loop(nl); }, normal_);
      check_sanity(t);
      for_each_block(*this, parallel_threads(), s_.n, after_block);
      return;
    }
    if (governed()) govern();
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
  // Every contact now, the state untouched (loops/serial.hpp): visit(i, j, f,
  // branch), j = kWallPartner for a wall. For observers (the coarse-grained stress).
  static constexpr std::size_t kWallPartner = static_cast<std::size_t>(-1);
  template <class Visit>
  void for_each_contact(Visit&& visit) const;
  // visit(i, j), i < j, for every pair that can overlap now: the listed pairs (all
  // within the skin) or the chain's neighbours. O(pairs), for observers.
  template <class Visit>
  void for_each_pair_in_reach(Visit&& visit) const {
    if (chain_) {
      for (std::size_t k = 0; k + 1 < s_.n; ++k) visit(k, k + 1);
    } else {
      for (const Pair& p : pairs_) visit(static_cast<std::size_t>(p.i), static_cast<std::size_t>(p.j));
    }
  }
  double max_overlap_fraction_seen() const { return max_rel_overlap_; }

  // Wall w's drive displacement s(t) along its motion axis [m].
  double wall_displacement(std::size_t w, double t) const { return walls_[w].drive.at(t).position_m; }
  // A plane wall's level n . x = offset + s(t) [m]; for another shape its
  // displacement s(t).
  double wall_level(std::size_t w, double t) const {
    const Plane<D>* p = walls_[w].plane();
    return (p ? p->offset_m : 0.0) + wall_displacement(w, t);
  }
  // Distance of grain i's centre from wall w now, on the grains' side [m].
  double wall_distance(std::size_t i, std::size_t w) const {
    return std::visit([&](const auto& sh) { return sh.placed(wall_displacement(w, time_)).distance(s_.position(i)); },
                      walls_[w].shape);
  }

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
  double wall_overlap(std::size_t i, std::size_t w) const { return s_.radius[i] - wall_distance(i, w); }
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
    V inward;
    const double xi = s_.radius[i] - std::visit(
                                         [&](const auto& sh) {
                                           return sh.placed(wall_displacement(w, time_)).probe(s_.position(i), inward);
                                         },
                                         walls_[w].shape);
    if (xi <= 0.0) return 0.0;
    const V wall_vel = walls_[w].motion_axis() * walls_[w].drive.at(time_).velocity_m_s;
    const double rate = -(dot(inward, s_.velocity(i)) - dot(inward, wall_vel));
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

  // initialize() and resume(): dt against the contact and damping times (startup.hpp).
  void check_time_step() const;

  void require_initialized() const {
    if (!initialized_) throw ParameterError("run: call initialize() first");
  }

  // Start-up (startup.hpp).
  void layout();
  StartupReport startup_report() const;
  double damping_time_estimate(const PairCoefficients& pc, double v) const;
  double contact_time_estimate(const PairCoefficients& pc, double v) const;

  // The pair list (pair_list.hpp).
  bool needs_rebuild();
  double max_displacement2(std::size_t a, std::size_t e) const;
  void rebuild_pairs();
  void carry_history();

  // The column's fast paths (loops/axial.hpp).
  bool detect_axial() const;
  template <class NL>
  void axial_contact_loop(const NL& nl);
  template <class NL>
  void axial_wall_loop(const NL& nl, std::size_t& contacts, double& max_rel);
  bool detect_chain() const;
  void setup_chain();
  template <class NL>
  void chain_contact_loop(const NL& nl);

  // The reference loop (loops/serial.hpp); its pieces serve the threaded loop too.
  template <class NL, class TL>
  [[gnu::always_inline]] bool pair_contact(std::size_t k, std::size_t i, std::size_t j, const NL& nl, const TL& tl,
                                           V& fi, A& ti, A& tj, double& rel);
  [[gnu::always_inline]] bool pair_touching(std::size_t i, std::size_t j, V& d, double& dist2) const;
  bool pair_touching(std::size_t i, std::size_t j) const { V d; double dist2; return pair_touching(i, j, d, dist2); }
  template <class NL, class TL>
  [[gnu::always_inline]] void pair_force(std::size_t k, std::size_t i, std::size_t j, const NL& nl, const TL& tl,
                                         V& fi, A& ti, A& tj, double& rel);
  template <class NL, class TL>
  [[gnu::always_inline]] void pair_force_at(std::size_t k, std::size_t i, std::size_t j, const NL& nl, const TL& tl,
                                            double dt, V& hist, V& fi, A& ti, A& tj, double& rel) const;
  template <class NL, class TL, class Placed>
  [[gnu::always_inline]] bool wall_contact(std::size_t w, std::size_t c, std::size_t i, const NL& nl, const TL& tl,
                                           const Placed& shape, const V& wall_vel, V& f, A& t, double& rel);
  template <class NL, class TL, class Placed>
  [[gnu::always_inline]] bool wall_contact_at(std::size_t w, std::size_t i, const NL& nl, const TL& tl,
                                              const Placed& shape, const V& wall_vel, double dt, V& hist, V& f, A& t,
                                              double& rel, double& xi) const;
  template <class NL, class TL>
  void contact_loop(const NL& nl, const TL& tl);
  static constexpr std::size_t kSerial = static_cast<std::size_t>(-1);  // block_forces: the whole serial loop
  static constexpr std::uint32_t kSlotFlag = std::uint32_t{1} << 31;  // touching_: a boundary slot
  template <class NL, class TL>
  [[gnu::always_inline]] void block_forces(const NL& nl, const TL& tl, std::size_t block, std::size_t a, std::size_t e,
                                           std::size_t cursor, std::size_t& contacts, double& max_rel);
  void add_incoming(std::size_t t);
  template <class NL, class TL>
  [[gnu::always_inline]] void block_walls(const NL& nl, const TL& tl, std::size_t w, std::size_t c0, std::size_t c1,
                                          std::size_t& contacts, double& max_rel);

  // The threaded block loop (loops/threaded.hpp).
  template <class NL, class TL, class AfterBlock>
  void threaded_contact_loop(const NL& nl, const TL& tl, AfterBlock& after_block);
  void rebalance();
  bool pair_touches(std::size_t k) const;
  std::size_t block_of(std::size_t g) const;
  void build_parts();

  void add_force(std::size_t i, const V& f) {
    for (int d = 0; d < D; ++d) s_.force[d * s_.n + i] += f[d];
  }
  void add_torque(std::size_t i, const A& t) {
    for (int d = 0; d < kR; ++d) s_.torque[d * s_.n + i] += t[d];
  }

  // The sanity check (sanity.hpp).
  double finite_sum(std::size_t d0, std::size_t a, std::size_t e) const;
  void check_sanity(double t, bool threaded = false) const;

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
  std::vector<std::uint32_t> touching_, own_;  // parallel to pairs_: block_forces' touching pairs, per block
  std::vector<double> pair_geo_, pair_out_;    // pair_geo_rows, kPairOut<D> * pairs: pair_batch's in and out
  KernelIsa kernel_isa_;
  GrainView<D> grain_view() const {
    return {s_.pos.data(),         s_.vel.data(), s_.angvel.data(), s_.radius.data(), inv_radius_.data(), s_.n,
            pair_coef_.data(), coef_mask_};
  }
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
  bool can_thread_ = false;  // set up for threads_ threads (startup)
  bool parallel_ = false;    // using them now (the governor may switch it off and on)
  ThreadGovernor governor_;
  bool governed() const { return can_thread_ && !axial_ && opt_.adaptive_threads; }
  void govern();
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
  double drag_ = 0.0;  // drag_per_s once t >= drag_from_s, else 0 [1/s]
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

// The definitions of Simulation's parts, one file each.
#include "shakedem/engine/startup.hpp"
#include "shakedem/engine/pair_list.hpp"
#include "shakedem/engine/loops/axial.hpp"
#include "shakedem/engine/loops/serial.hpp"
#include "shakedem/engine/loops/threaded.hpp"
#include "shakedem/engine/sanity.hpp"
#include "shakedem/engine/checkpoint.hpp"
