// The bed's fill, its settling (pour, compaction, settle again) and the
// cache of settled beds (docs/model.md, section 16.1).
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <numbers>
#include <numeric>
#include <random>

#include "shakedem/base/atomic_file.hpp"
#include "shakedem/base/checkpoint.hpp"
#include "shakedem/engine/neighbor/spatial_order.hpp"
#include "shakedem/experiment/bed/bed.hpp"
#include "shakedem/experiment/bed/box.hpp"
#include "shakedem/geometry/drive.hpp"
#include "shakedem/model/model.hpp"

namespace shakedem {

namespace {

// Uniform in [0, 1) from the top 53 bits: the same on every standard library
// (std::uniform_real_distribution is not specified bit for bit).
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1p-53; }

// The bed's grains are numbered in spatial order (engine/neighbor/spatial_order.hpp,
// cells of one largest diameter): the threads' blocks are then slabs of the
// bed, and neighbours are near each other in memory. Applied to the fill,
// at every hand-over between settling phases and to the settled bed.
std::vector<std::size_t> bed_order(int dim, const std::vector<double>& pos, const BedSpec& b) {
  return spatial_order(dim, pos, 2.0 * b.radius_max_m);
}

// a[d * n + order[k]] -> a[d * n + k] for every component d.
std::vector<double> permuted(const std::vector<double>& a, const std::vector<std::size_t>& order) {
  const std::size_t n = order.size();
  std::vector<double> out(a.size());
  for (std::size_t base = 0; base < a.size(); base += n)
    for (std::size_t k = 0; k < n; ++k) out[base + k] = a[base + order[k]];
  return out;
}

// The grains of `s` (positions, radii and, when present, velocities and spins) renumbered in bed_order.
void order_spatially(SettledBed& s, const BedSpec& b) {
  const std::vector<std::size_t> order = bed_order(s.dimension, s.pos, b);
  s.pos = permuted(s.pos, order);
  s.radius = permuted(s.radius, order);
  if (!s.vel.empty()) s.vel = permuted(s.vel, order);
  if (!s.angvel.empty()) s.angvel = permuted(s.angvel, order);
}

}  // namespace

// --- fill --------------------------------------------------------------------

SettledBed random_fill(const BedSpec& b) {
  validate(b);
  const int dim = b.dimension;
  const std::size_t n = static_cast<std::size_t>(b.grains);
  std::mt19937_64 rng(b.seed);
  SettledBed s;
  s.dimension = dim;
  s.radius.resize(n);
  double solid = 0;
  for (std::size_t i = 0; i < n; ++i) {
    s.radius[i] = b.radius_m + (b.radius_max_m - b.radius_m) * uniform01(rng);
    solid += solid_measure(dim, s.radius[i]);
  }
  // The centres keep R_max from the side walls: the fill fraction refers to
  // the region the grains can reach, (W - 2 R_max)^(D-1) x (H - 2 R_max) in
  // a box, pi (W - 2 R_max)^2 / 4 x (H - 2 R_max) in a cylinder (the
  // placement draws in the square and keeps what lies in the disc).
  const double side = b.width_m - 2.0 * b.radius_max_m;
  const double footprint = dim == 2                    ? side
                           : b.container == "cylinder" ? std::numbers::pi * side * side / 4.0
                                                       : side * side;
  const double height = solid / (b.fill_fraction * footprint) + 2.0 * b.radius_max_m;
  s.pos.assign(static_cast<std::size_t>(dim) * n, 0.0);
  // Random sequential placement with rejection (the fill fraction 0.3 is far
  // below jamming). A candidate is rejected when it overlaps any grain placed
  // before; those are looked up in cells of side >= 2 R_max (a grain that
  // can overlap lies in the candidate's cell or a neighbouring one), so a
  // grain costs O(1), not O(n), and the decisions, hence the fill, are the
  // same as testing every earlier grain.
  const double cells_per_axis_max = 1 << 10;
  std::array<int, 3> cells{1, 1, 1};
  std::array<double, 3> extent{b.width_m, b.width_m, b.width_m};
  extent[static_cast<std::size_t>(dim - 1)] = height;
  for (int d = 0; d < dim; ++d)  // clamped before the cast: no overflow whatever the box
    cells[static_cast<std::size_t>(d)] = static_cast<int>(
        std::clamp(std::floor(extent[static_cast<std::size_t>(d)] / (2.0 * b.radius_max_m)), 1.0, cells_per_axis_max));
  const auto cell_of = [&](const double* p, int d) {
    const auto u = static_cast<std::size_t>(d);
    return static_cast<int>(std::clamp(std::floor(p[d] / extent[u] * cells[u]), 0.0, cells[u] - 1.0));
  };
  std::vector<std::vector<std::uint32_t>> grid(static_cast<std::size_t>(cells[0]) * cells[1] * cells[2]);
  const auto cell_index = [&](const std::array<int, 3>& c) {
    return (static_cast<std::size_t>(c[2]) * cells[1] + c[1]) * cells[0] + c[0];
  };
  const std::int64_t max_tries = 100000;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = s.radius[i];
    bool placed = false;
    for (std::int64_t t = 0; t < max_tries && !placed; ++t) {
      double p[3] = {0, 0, 0};
      for (int d = 0; d < dim - 1; ++d) p[d] = r + (b.width_m - 2.0 * r) * uniform01(rng);
      p[dim - 1] = r + (height - 2.0 * r) * uniform01(rng);
      placed = b.container != "cylinder" || inside_container(b, p[0], p[1], r);
      std::array<int, 3> lo{0, 0, 0}, hi{0, 0, 0};
      for (int d = 0; d < dim; ++d) {
        const int c = cell_of(p, d);
        lo[static_cast<std::size_t>(d)] = std::max(c - 1, 0);
        hi[static_cast<std::size_t>(d)] = std::min(c + 1, cells[static_cast<std::size_t>(d)] - 1);
      }
      std::array<int, 3> c{};
      for (c[2] = lo[2]; c[2] <= hi[2] && placed; ++c[2])
        for (c[1] = lo[1]; c[1] <= hi[1] && placed; ++c[1])
          for (c[0] = lo[0]; c[0] <= hi[0] && placed; ++c[0])
            for (const std::uint32_t j : grid[cell_index(c)]) {
              double d2 = 0;
              for (int d = 0; d < dim; ++d) {
                const double dx = p[d] - s.pos[static_cast<std::size_t>(d) * n + j];
                d2 += dx * dx;
              }
              const double rr = r + s.radius[j];
              if (d2 <= rr * rr) {
                placed = false;
                break;
              }
            }
      if (placed) {
        for (int d = 0; d < dim; ++d) s.pos[static_cast<std::size_t>(d) * n + i] = p[d];
        std::array<int, 3> home{0, 0, 0};
        for (int d = 0; d < dim; ++d) home[static_cast<std::size_t>(d)] = cell_of(p, d);
        grid[cell_index(home)].push_back(static_cast<std::uint32_t>(i));
      }
    }
    if (!placed)
      throw ParameterError(fmt::format("bed.fill_fraction = {:g}: grain {} found no free place in {} tries",
                                       b.fill_fraction, i, max_tries));
  }
  order_spatially(s, b);
  return s;
}

// --- cache -------------------------------------------------------------------

// The contact parameters a settling reads, from the laws' own lists
// (LawParam, model/model.hpp): the scenario's two laws and the pour's
// (its normal law with cundall_strack), each as key=value, in list order.
// A parameter a law adds to its list enters the key with it.
namespace {
std::string contact_key(const ContactSpec& c) {
  const std::vector<LawParam> params = law_params(c, {CundallStrack::keyword});
  std::string out = fmt::format("normal={} tangential={}", c.normal, c.tangential);
  for (const LawParam& p : params) {
    if (p.number) out += fmt::format(" {}={:a}", p.key, c.*p.number);
    if (p.flag) out += fmt::format(" {}={}", p.key, c.*p.flag);
  }
  return out;
}
}  // namespace

std::string bed_cache_key(const BedModel& m) {
  const BedSpec& b = m.bed;
  // Hex floats: the exact bits, no rounding in the text.
  const std::string text = fmt::format(
      "format={} dim={} grains={} r={:a} rmax={:a} w={:a} young={:a} poisson={:a} density={:a} seed={} fill={:a} "
      "ke={:a} check={:a} max={:a} {} dt={:a} g={:a} integrator={} c0={:a} skin={:a}",
      kBedCacheFormat, b.dimension, b.grains, b.radius_m, b.radius_max_m, b.width_m, b.material.young_pa,
      b.material.poisson, b.material.density_kg_m3, b.seed, b.fill_fraction, b.settle_energy_fraction, b.settle_check_s,
      b.settle_max_time_s, contact_key(m.sim.contact), m.sim.dt_s, m.sim.gravity_m_s2, m.sim.integrator,
      m.sim.gear_c0, m.sim.skin_fraction);
  std::string extra;
  if (b.container != "box") extra += " container=" + b.container;  // box beds keep their cache
  if (b.compaction_periods > 0)
    extra += fmt::format(" compaction={} gc={:a} ac={:a}", b.compaction_periods, b.compaction_gamma,
                         b.compaction_amplitude_m);
  extra += fmt::format(" pdrag={:a} rdrag={:a} hold={:a}", b.pour_drag_per_s, b.relax_drag_per_s, b.check_time_s);
  std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a 64
  for (unsigned char ch : text + extra) {
    h ^= ch;
    h *= 0x100000001b3ULL;
  }
  return fmt::format("{:016x}", h);
}

std::filesystem::path bed_cache_path(const BedModel& m) {
  return m.cache_dir / fmt::format("bed_{}d_{}_{}.ckpt", m.bed.dimension, m.bed.grains, bed_cache_key(m));
}

namespace {

// The cache file (a checkpoint file, docs/checkpoint.md): the settled bed in
// bed order and the check phase's Simulation records (`state`).
CheckpointWriter cache_records(const SettledBed& s, const std::string& key, CheckpointWriter state) {
  state.put_text("experiment", "settled_bed");
  state.put_int("bed.cache_format", kBedCacheFormat);
  state.put_text("bed.key", key);
  state.put_int("bed.dimension", s.dimension);
  state.put_int("bed.grains", static_cast<std::int64_t>(s.size()));
  state.put("bed.position_m", s.pos);
  state.put("bed.radius_m", s.radius);
  state.put("bed.velocity_m_s", s.vel);
  state.put("bed.angular_velocity_rad_s", s.angvel);
  state.put("bed.settle_time_s", s.settle_time_s);
  state.put("bed.kinetic_energy_per_grain_j", s.kinetic_energy_per_grain_j);
  state.put("bed.max_speed_m_s", s.max_speed_m_s);
  return state;
}

// Reads a cache file; false if it is missing, from another format or key, or
// damaged (its checksum or a record does not check out): then the bed is
// settled again and the file replaced.
bool read_cache(const std::filesystem::path& path, const BedModel& m, const std::string& key, SettledBed& s) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  try {
    const CheckpointReader r = CheckpointReader::load(path);
    if (r.text("experiment") != "settled_bed" || r.i64("bed.cache_format") != kBedCacheFormat ||
        r.text("bed.key") != key || r.i64("bed.dimension") != m.bed.dimension || r.i64("bed.grains") != m.bed.grains)
      return false;
    const int dim = m.bed.dimension;
    const std::size_t n = static_cast<std::size_t>(m.bed.grains);
    const int spins = dim == 3 ? 3 : 1;
    SettledBed out;
    out.dimension = dim;
    out.pos = r.f64s("bed.position_m", static_cast<std::size_t>(dim) * n);
    out.radius = r.f64s("bed.radius_m", n);
    out.vel = r.f64s("bed.velocity_m_s", static_cast<std::size_t>(dim) * n);
    out.angvel = r.f64s("bed.angular_velocity_rad_s", static_cast<std::size_t>(spins) * n);
    out.settle_time_s = r.f64("bed.settle_time_s");
    out.kinetic_energy_per_grain_j = r.f64("bed.kinetic_energy_per_grain_j");
    out.max_speed_m_s = r.f64("bed.max_speed_m_s");
    for (const auto* v : {&out.pos, &out.radius, &out.vel, &out.angvel})
      for (const double x : *v)
        if (!std::isfinite(x)) return false;
    for (const double x : out.radius)
      if (!(x > 0.0)) return false;
    s = std::move(out);
    return true;
  } catch (const ParameterError&) {
    return false;
  }
}

// Translation only: a sphere spinning about its contact normal (a "drilling"
// spin, e.g. about z on the floor) has no contact-point velocity, so no law
// of the engine damps it (there is no torsional friction), and it does not
// move the grain. Rotation does not count for "at rest".
template <int D>
double translational_kinetic_energy(const Simulation<D>& sim) {
  double e = 0;
  for (std::size_t i = 0; i < sim.size(); ++i) {
    const Vec<D> v = sim.state().velocity(i);
    e += 0.5 * sim.state().mass[i] * dot(v, v);
  }
  return e;
}

// f_c = sqrt(Gamma_c g / A_c) / (2 pi) [Hz]: the compaction's frequency.
double compaction_frequency_hz(const BedSpec& b, double g) {
  return std::sqrt(b.compaction_gamma * g / b.compaction_amplitude_m) / (2.0 * std::numbers::pi);
}

// The compaction must be resolved by the time step and end in reasonable time
// (checked before anything is settled).
// Runs `sim` until the translational kinetic energy per grain is below
// `threshold` [J] (checked every b.settle_check_s) and t >= min_time_s [s]
// of this simulation's time; false if b.settle_max_time_s passes first.
// `ke` gets the last value checked [J].
// The progress line of one settling: reports at most every `every_s` of wall time.
class Progress {
 public:
  Progress(const SettleReporter& r, double mgr, double fraction, int phases) : r_(r), mgr_(mgr) {
    p_.threshold_mgr = fraction;
    p_.phases = phases;
  }
  void begin(const char* phase) {
    p_.phase = phase;
    ++p_.phase_index;
  }
  // At a check of the settling (every settle_check_s simulated): Ctrl-C, then
  // a report if every_s of wall time passed since the last.
  template <int D>
  void at(const Simulation<D>& s, double phase_max_s, double ke_per_grain) {
    if (r_.cancel && r_.cancel->load(std::memory_order_relaxed)) throw Cancelled{};
    if (!r_.report) return;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    if (wall < next_) return;
    next_ = wall + r_.every_s;
    p_.wall_s = wall;
    p_.simulated_s = s.time();
    p_.phase_max_s = phase_max_s;
    p_.kinetic_energy_mgr = ke_per_grain / mgr_;
    p_.max_speed_m_s = 0;
    for (std::size_t i = 0; i < s.size(); ++i)
      p_.max_speed_m_s = std::max(p_.max_speed_m_s, norm(s.state().velocity(i)));
    r_.report(p_);
  }

 private:
  const SettleReporter& r_;
  double mgr_;
  SettleProgress p_;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
  double next_ = 0;  // the first report after every_s, not at once
};

template <int D>
bool run_until_at_rest(Simulation<D>& sim, const BedSpec& b, double threshold, double min_time_s, double& ke,
                       Progress& progress) {
  const double n = static_cast<double>(sim.size());
  const std::int64_t every = std::max<std::int64_t>(1, sim.steps_for(b.settle_check_s));
  const std::int64_t max_steps = sim.steps_for(b.settle_max_time_s);
  ke = INFINITY;
  bool settled = false;
  sim.run_every(max_steps, every, [&](const Simulation<D>& s) {
    if (s.step_count() % every != 0) return true;  // the last step
    ke = translational_kinetic_energy(s) / n;
    settled = s.time() >= min_time_s && ke < threshold;
    progress.at(s, b.settle_max_time_s, ke);
    return !settled;
  });
  return settled;
}

template <int D>
[[noreturn]] void not_settled(const Simulation<D>& sim, const BedSpec& b, double threshold, double ke,
                              const char* phase) {
  std::size_t fastest = 0;
  double vmax = 0;
  for (std::size_t i = 0; i < sim.size(); ++i)
    if (const double v = norm(sim.state().velocity(i)); v > vmax) vmax = v, fastest = i;
  throw SimulationError(fmt::format(
      "bed: not settled ({}) within settle_max_time_s = {:g} s (--settle-max-time, per phase): kinetic energy per "
      "grain {:.3g} J = "
      "{:.3g} m g R, threshold {:g} m g R (--settle-energy); fastest grain {} at height {:.4g} m, {:.3g} m/s "
      "(slow impacts are nearly elastic with Hertz-Brilliantov, rolling spheres lose little energy, and grains "
      "without static friction creep; raise --settle-max-time or --settle-energy)",
      phase, b.settle_max_time_s, ke, ke / (threshold / b.settle_energy_fraction), b.settle_energy_fraction, fastest,
      sim.state().position(fastest)[D - 1], vmax));
}

// A new simulation of the box with floor drive `floor`, continuing from the
// grains of `from` (positions, velocities, angular velocities), initialized.
template <int D>
std::unique_ptr<Simulation<D>> continue_in(const Simulation<D>& from, const BedModel& m, const SimulationOptions& so,
                                           const Drive& floor) {
  auto to = std::make_unique<Simulation<D>>(so, std::vector<Material>{m.bed.material});
  add_container<D>(*to, m.bed, floor);
  const State<D>& s = from.state();
  for (const std::size_t i : bed_order(D, s.pos, m.bed))
    to->add_particle(s.position(i), s.radius[i], 0, s.velocity(i), s.angular_velocity(i), InertiaShape::sphere);
  to->initialize();
  return to;
}

// The settled bed; `state` gets the check phase's Simulation as it stopped
// (Simulation::save: velocities, spins, tangential springs, the integrator's
// derivatives), in that Simulation's numbering.
template <int D>
SettledBed settle_in(const BedModel& m, SettledBed fill, const SettleReporter& reporter, CheckpointWriter& state) {
  const BedSpec& b = m.bed;
  SimulationOptions so = m.sim;  // the scenario's law: the compaction and the check
  so.report_restitution = false;
  const double g = m.sim.gravity_m_s2;
  const double mgr = sphere_mass(b.radius_m, b.material.density_kg_m3) * g * b.radius_m;
  const double threshold = b.settle_energy_fraction * mgr;
  double top = 0;
  for (std::size_t i = 0; i < fill.size(); ++i) top = std::max(top, fill.z(i) + fill.radius[i]);
  const double t_fall = std::sqrt(2.0 * top / g);
  // Pour: static friction (a pile that sticks) and background damping once
  // the top of the fill could have landed (the fill falls freely; rattlers
  // rolling on the floor and slow, nearly elastic bounces die out in ~1 / c).
  SimulationOptions pour = so;
  pour.contact.tangential = CundallStrack::keyword;
  pour.drag_per_s = b.pour_drag_per_s;
  pour.drag_from_s = t_fall;
  // Relax: the scenario's equilibria, damped. Without static friction these
  // are the frictionless ones (Haff-Werner's force vanishes at rest), which
  // the frictionless law reaches faster (no viscous force on the slip).
  SimulationOptions relax = so;
  if (so.contact.tangential != CundallStrack::keyword) relax.contact.tangential = Frictionless::keyword;
  relax.drag_per_s = b.relax_drag_per_s;
  Progress progress(reporter, mgr, b.settle_energy_fraction, b.compaction_periods > 0 ? 4 : 3);
  double ke = INFINITY, settle_time = 0;
  // 1. Pour: the fill falls and comes to rest.
  progress.begin("pour");
  auto sim = std::make_unique<Simulation<D>>(pour, std::vector<Material>{b.material});
  add_container<D>(*sim, b, Drive{});
  add_grains<D>(*sim, fill);
  sim->initialize();
  if (!run_until_at_rest(*sim, b, threshold, t_fall, ke, progress)) not_settled(*sim, b, threshold, ke, "the pour");
  settle_time += sim->time();
  // 2. Compaction, with the scenario's law: the floor wiggles,
  // s = A_c (1 - cos w_c t) (from rest to rest in each period), for
  // compaction_periods at Gamma_c = A_c w_c^2 / g.
  if (b.compaction_periods > 0) {
    progress.begin("compaction");
    DriveSpec ds;
    ds.kind = "wiggle";
    ds.amplitude_m = b.compaction_amplitude_m;
    ds.frequency_hz = compaction_frequency_hz(b, g);
    sim = continue_in(*sim, m, so, Drive(ds));
    const double length = b.compaction_periods / ds.frequency_hz;
    const std::int64_t check = std::max<std::int64_t>(1, sim->steps_for(b.settle_check_s));
    const double n = static_cast<double>(sim->size());
    sim->run_every(sim->steps_for(length), check, [&](const Simulation<D>& s) {
      progress.at(s, length, translational_kinetic_energy(s) / n);
      return true;
    });
    settle_time += sim->time();
  }
  // 3. Relax: damped, to the scenario's equilibrium.
  progress.begin("relax");
  sim = continue_in(*sim, m, relax, Drive{});
  if (!run_until_at_rest(*sim, b, threshold, 0.0, ke, progress))
    not_settled(*sim, b, threshold, ke, b.compaction_periods > 0 ? "relaxing after the compaction" : "relaxing");
  settle_time += sim->time();
  // 4. Check: the scenario's own law, undamped, keeps the bed at rest.
  progress.begin("check");
  sim = continue_in(*sim, m, so, Drive{});
  if (!run_until_at_rest(*sim, b, threshold, b.check_time_s, ke, progress))
    not_settled(*sim, b, threshold, ke, "the check without damping");
  settle_time += sim->time();
  sim->save(state);
  SettledBed out;
  out.dimension = D;
  out.pos = sim->state().pos;
  out.radius = sim->state().radius;
  out.vel = sim->state().vel;
  out.angvel = sim->state().angvel;
  order_spatially(out, b);
  out.settle_time_s = settle_time;
  out.kinetic_energy_per_grain_j = ke;
  for (std::size_t i = 0; i < sim->size(); ++i)
    out.max_speed_m_s = std::max(out.max_speed_m_s, norm(sim->state().velocity(i)));
  return out;
}

}  // namespace

void check_compaction(const BedModel& m) {
  const BedSpec& b = m.bed;
  if (b.compaction_periods <= 0) return;
  const double f = compaction_frequency_hz(b, m.sim.gravity_m_s2);
  const double period_s = 1.0 / f;
  if (!(period_s >= 50.0 * m.sim.dt_s))
    parameter_fail("bed.compaction_amplitude_m", b.compaction_amplitude_m, "m",
                   fmt::format("gives a compaction period of {:.3g} s at bed.compaction_gamma = {:g}, below 50 time "
                               "steps of integrator.dt_s = {:g} s: raise the amplitude, lower the Gamma or the step",
                               period_s, b.compaction_gamma, m.sim.dt_s));
  if (!(b.compaction_periods * period_s <= b.settle_max_time_s))
    parameter_fail("bed.compaction_periods", b.compaction_periods, "",
                   fmt::format("take {:.3g} s at {:.3g} Hz (from bed.compaction_amplitude_m = {:g} m and "
                               "bed.compaction_gamma = {:g}), beyond bed.settle_max_time_s = {:g} s",
                               b.compaction_periods * period_s, f, b.compaction_amplitude_m, b.compaction_gamma,
                               b.settle_max_time_s));
}

SettledBed settle_bed(const BedModel& m, const SettleReporter& progress) {
  validate(m.bed);
  check_compaction(m);
  const std::string key = bed_cache_key(m);
  const std::filesystem::path path = bed_cache_path(m);
  SettledBed s;
  if (read_cache(path, m, key, s)) {
    s.from_cache = true;
    s.cache_file = path;
    return s;
  }
  SettledBed fill = random_fill(m.bed);
  CheckpointWriter state;
  s = m.bed.dimension == 3 ? settle_in<3>(m, std::move(fill), progress, state)
                           : settle_in<2>(m, std::move(fill), progress, state);
  make_output_dir(m.cache_dir, "--cache-dir");
  exempt_from_lists(m.cache_dir);  // shared by commands: inside a result folder too, never its files
  cache_records(s, key, std::move(state)).save(path);
  s.cache_file = path;
  s.from_cache = false;
  return s;
}

}  // namespace shakedem
