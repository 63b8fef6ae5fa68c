#include "shakedem/experiment/bed/bed.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <numbers>
#include <numeric>
#include <random>
#include <sstream>

#include "shakedem/experiment/bed/rigid_bed.hpp"
#include "shakedem/geometry/drive.hpp"
#include "shakedem/engine/neighbor/spatial_order.hpp"
#include "shakedem/base/atomic_file.hpp"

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

// The grains of `s` (positions and radii) renumbered in bed_order.
void order_spatially(SettledBed& s, const BedSpec& b) {
  const std::vector<std::size_t> order = bed_order(s.dimension, s.pos, b);
  s.pos = permuted(s.pos, order);
  s.radius = permuted(s.radius, order);
}

double grain_mass(double r, double density) { return 4.0 / 3.0 * std::numbers::pi * r * r * r * density; }

// Solid measure of a grain: area pi R^2 in 2D, volume (4/3) pi R^3 in 3D.
double solid_measure(int dim, double r) {
  return dim == 2 ? std::numbers::pi * r * r : 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

void check_dimension(int d) {
  if (d != 2 && d != 3) parameter_fail("bed.dimension", d, "", "must be 2 (discs in a plane) or 3 (spheres)");
}

double mean_radius(const SettledBed& s) {
  double sum = 0;
  for (double r : s.radius) sum += r;
  return sum / static_cast<double>(s.size());
}

}  // namespace

void validate(const BedSpec& b) {
  check_dimension(b.dimension);
  if (b.grains < 1) parameter_fail("bed.grains", b.grains, "", "must be an integer >= 1");
  require_positive("bed.radius_m", b.radius_m, "m");
  require_positive("bed.radius_max_m", b.radius_max_m, "m");
  if (b.radius_max_m < b.radius_m)
    parameter_fail("bed.radius_max_m", b.radius_max_m, "m",
                   fmt::format("must be >= bed.radius_m = {:g} m (radii uniform in [radius_m, radius_max_m])",
                               b.radius_m));
  require_positive("bed.width_m", b.width_m, "m");
  if (!(b.width_m > 2.0 * b.radius_max_m))
    parameter_fail("bed.width_m", b.width_m, "m",
                   fmt::format("must be > one grain diameter 2 radius_max_m = {:g} m", 2.0 * b.radius_max_m));
  b.material.validate("bed.material");
  require_open_range("bed.fill_fraction", b.fill_fraction, "", 0.0, 0.5);
  require_positive("bed.settle_energy_fraction", b.settle_energy_fraction, "");
  require_positive("bed.settle_check_s", b.settle_check_s, "s");
  require_positive("bed.settle_max_time_s", b.settle_max_time_s, "s");
  if (b.compaction_periods < 0)
    parameter_fail("bed.compaction_periods", b.compaction_periods, "", "must be an integer >= 0 (0: no compaction)");
  if (b.compaction_periods > 0) {
    if (!(b.compaction_gamma > 1.0))
      parameter_fail("bed.compaction_gamma", b.compaction_gamma, "",
                     "must be > 1 (at Gamma <= 1 the floor never lifts the bed: no compaction)");
    require_positive("bed.compaction_amplitude_m", b.compaction_amplitude_m, "m");
  }
}

BedModel default_bed_model() {
  BedModel m;
  m.bed = BedSpec{};
  m.sim.dt_s = 2e-6;
  m.sim.contact.normal = "hertz_brilliantov";
  m.sim.contact.tangential = "haff_werner";
  m.sim.contact.dissipation_s = 3e-6;
  m.sim.contact.friction = 0.5;
  m.sim.contact.tangential_damping_kg_s = 0.3;
  return m;
}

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
  // the region the grains can reach, (W - 2 R_max)^(D-1) x (H - 2 R_max).
  const double side = b.width_m - 2.0 * b.radius_max_m;
  const double footprint = dim == 2 ? side : side * side;
  const double height = solid / (b.fill_fraction * footprint) + 2.0 * b.radius_max_m;
  s.pos.assign(static_cast<std::size_t>(dim) * n, 0.0);
  // Random sequential placement with rejection (O(n^2) per grain: fine for the
  // beds this is for; the fill fraction 0.3 is far below jamming).
  const std::int64_t max_tries = 100000;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = s.radius[i];
    bool placed = false;
    for (std::int64_t t = 0; t < max_tries && !placed; ++t) {
      double p[3];
      for (int d = 0; d < dim - 1; ++d) p[d] = r + (b.width_m - 2.0 * r) * uniform01(rng);
      p[dim - 1] = r + (height - 2.0 * r) * uniform01(rng);
      placed = true;
      for (std::size_t j = 0; j < i && placed; ++j) {
        double d2 = 0;
        for (int d = 0; d < dim; ++d) {
          const double dx = p[d] - s.pos[static_cast<std::size_t>(d) * n + j];
          d2 += dx * dx;
        }
        const double rr = r + s.radius[j];
        if (d2 <= rr * rr) placed = false;
      }
      if (placed)
        for (int d = 0; d < dim; ++d) s.pos[static_cast<std::size_t>(d) * n + i] = p[d];
    }
    if (!placed)
      throw ParameterError(fmt::format("bed.fill_fraction = {:g}: grain {} found no free place in {} tries",
                                       b.fill_fraction, i, max_tries));
  }
  order_spatially(s, b);
  return s;
}

// --- cache -------------------------------------------------------------------

std::string bed_cache_key(const BedModel& m) {
  const BedSpec& b = m.bed;
  const ContactSpec& c = m.sim.contact;
  // Hex floats: the exact bits, no rounding in the text.
  const std::string text = fmt::format(
      "format={} dim={} grains={} r={:a} rmax={:a} w={:a} young={:a} poisson={:a} density={:a} seed={} fill={:a} "
      "ke={:a} check={:a} max={:a} normal={} tangential={} ad={:a} clamp={} k={:a} e={:a} gt={:a} mu={:a} dt={:a} "
      "g={:a} integrator={} c0={:a} skin={:a}",
      kBedCacheFormat, b.dimension, b.grains, b.radius_m, b.radius_max_m, b.width_m, b.material.young_pa,
      b.material.poisson, b.material.density_kg_m3, b.seed, b.fill_fraction, b.settle_energy_fraction,
      b.settle_check_s, b.settle_max_time_s, c.normal, c.tangential, c.dissipation_s, c.clamp_attractive,
      c.stiffness_n_m, c.restitution, c.tangential_damping_kg_s, c.friction, m.sim.dt_s, m.sim.gravity_m_s2,
      m.sim.integrator, m.sim.gear_c0, m.sim.skin_fraction);
  // Keys added later are appended only where they matter, so older caches keep their names.
  std::string extra =
      c.tangential == CundallStrack::keyword ? fmt::format(" kt={:a}", c.tangential_stiffness_ratio) : "";
  if (b.compaction_periods > 0)
    extra += fmt::format(" compaction={} gc={:a} ac={:a}", b.compaction_periods, b.compaction_gamma,
                         b.compaction_amplitude_m);
  std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a 64
  for (unsigned char ch : text + extra) {
    h ^= ch;
    h *= 0x100000001b3ULL;
  }
  return fmt::format("{:016x}", h);
}

std::filesystem::path bed_cache_path(const BedModel& m) {
  return m.cache_dir / fmt::format("bed_{}d_{}_{}.txt", m.bed.dimension, m.bed.grains, bed_cache_key(m));
}

namespace {

std::string cache_text(const SettledBed& s, const std::string& key) {
  const std::size_t n = s.size();
  std::string out = fmt::format(
      "# shakedem settled bed (positions [m] and radius [m] per grain, hex floats: exact bits)\n"
      "format {}\nkey {}\ndimension {}\ngrains {}\nsettle_time_s {:a}\nkinetic_energy_per_grain_j {:a}\n"
      "max_speed_m_s {:a}\n",
      kBedCacheFormat, key, s.dimension, n, s.settle_time_s, s.kinetic_energy_per_grain_j, s.max_speed_m_s);
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < s.dimension; ++d)
      fmt::format_to(std::back_inserter(out), "{:a} ", s.pos[static_cast<std::size_t>(d) * n + i]);
    fmt::format_to(std::back_inserter(out), "{:a}\n", s.radius[i]);
  }
  return out;
}

// Reads a cache file; false if it is missing, from another format or key, or broken.
bool read_cache(const std::filesystem::path& path, const BedModel& m, const std::string& key, SettledBed& s) {
  std::ifstream in(path);
  if (!in) return false;
  std::string line, word;
  std::getline(in, line);  // comment
  auto field = [&](const char* name) -> std::string {
    if (!std::getline(in, line)) return {};
    std::istringstream ls(line);
    std::string k, v;
    ls >> k >> v;
    return k == name ? v : std::string{};
  };
  if (field("format") != std::to_string(kBedCacheFormat)) return false;
  if (field("key") != key) return false;
  if (field("dimension") != std::to_string(m.bed.dimension)) return false;
  if (field("grains") != std::to_string(m.bed.grains)) return false;
  const std::string ts = field("settle_time_s"), ke = field("kinetic_energy_per_grain_j");
  const std::string vmax = field("max_speed_m_s");
  if (ts.empty() || ke.empty() || vmax.empty()) return false;
  const int dim = m.bed.dimension;
  const std::size_t n = static_cast<std::size_t>(m.bed.grains);
  SettledBed out;
  out.dimension = dim;
  out.settle_time_s = std::strtod(ts.c_str(), nullptr);
  out.kinetic_energy_per_grain_j = std::strtod(ke.c_str(), nullptr);
  out.max_speed_m_s = std::strtod(vmax.c_str(), nullptr);
  out.pos.assign(static_cast<std::size_t>(dim) * n, 0.0);
  out.radius.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d <= dim; ++d) {
      if (!(in >> word)) return false;
      char* end = nullptr;
      const double v = std::strtod(word.c_str(), &end);  // parses hex floats
      if (end == word.c_str() || !std::isfinite(v)) return false;
      if (d < dim) out.pos[static_cast<std::size_t>(d) * n + i] = v;
      else out.radius[i] = v;
    }
  }
  s = std::move(out);
  return true;
}

template <int D>
void add_box(Simulation<D>& sim, double width_m, const Drive& floor_drive) {
  sim.add_wall(horizontal_plate<D>("floor", 0.0, floor_drive));
  sim.add_wall(side_wall<D>("left", 0, 0.0, +1.0));
  sim.add_wall(side_wall<D>("right", 0, width_m, -1.0));
  if constexpr (D == 3) {
    sim.add_wall(side_wall<D>("front", 1, 0.0, +1.0));
    sim.add_wall(side_wall<D>("back", 1, width_m, -1.0));
  }
}

template <int D>
void add_grains(Simulation<D>& sim, const SettledBed& s) {
  const std::size_t n = s.size();
  for (std::size_t i = 0; i < n; ++i) {
    Vec<D> p{};
    for (int d = 0; d < D; ++d) p[d] = s.pos[static_cast<std::size_t>(d) * n + i];
    sim.add_particle(p, s.radius[i]);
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
void check_compaction(const BedModel& m) {
  const BedSpec& b = m.bed;
  if (b.compaction_periods <= 0) return;
  const double f = compaction_frequency_hz(b, m.sim.gravity_m_s2);
  const double period_s = 1.0 / f;
  if (!(period_s >= 50.0 * m.sim.dt_s))
    parameter_fail("bed.compaction_amplitude_m", b.compaction_amplitude_m, "m",
                   fmt::format("gives a compaction period of {:.3g} s at Gamma = {:g}, below 50 time steps of {:g} s: "
                               "raise the amplitude (--compaction-amplitude) or lower --compaction-gamma",
                               period_s, b.compaction_gamma, m.sim.dt_s));
  if (!(b.compaction_periods * period_s <= b.settle_max_time_s))
    parameter_fail("bed.compaction_periods", b.compaction_periods, "",
                   fmt::format("take {:.3g} s at {:.3g} Hz, beyond settle_max_time_s = {:g} s (--settle-max-time)",
                               b.compaction_periods * period_s, f, b.settle_max_time_s));
}

// Runs `sim` until the translational kinetic energy per grain is below
// `threshold` [J] (checked every b.settle_check_s) and t >= min_time_s [s]
// of this simulation's time; false if b.settle_max_time_s passes first.
// `ke` gets the last value checked [J].
template <int D>
bool run_until_at_rest(Simulation<D>& sim, const BedSpec& b, double threshold, double min_time_s, double& ke) {
  const double n = static_cast<double>(sim.size());
  const std::int64_t every = std::max<std::int64_t>(1, sim.steps_for(b.settle_check_s));
  const std::int64_t max_steps = sim.steps_for(b.settle_max_time_s);
  ke = INFINITY;
  bool settled = false;
  sim.run_every(max_steps, every, [&](const Simulation<D>& s) {
    if (s.step_count() % every != 0) return true;  // the last step
    ke = translational_kinetic_energy(s) / n;
    settled = s.time() >= min_time_s && ke < threshold;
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
      "bed: not settled ({}) within settle_max_time_s = {:g} s (--settle-max-time, per phase): kinetic energy per grain {:.3g} J = "
      "{:.3g} m g R, threshold {:g} m g R (--settle-energy); fastest grain {} at height {:.4g} m, {:.3g} m/s "
      "(slow impacts are nearly elastic with Hertz-Brilliantov, and rolling spheres lose little energy)",
      phase, b.settle_max_time_s, ke, ke / (threshold / b.settle_energy_fraction), b.settle_energy_fraction, fastest,
      sim.state().position(fastest)[D - 1], vmax));
}

// A new simulation of the box with floor drive `floor`, continuing from the
// grains of `from` (positions, velocities, angular velocities), initialized.
template <int D>
std::unique_ptr<Simulation<D>> continue_in(const Simulation<D>& from, const BedModel& m, const SimulationOptions& so,
                                           const Drive& floor) {
  auto to = std::make_unique<Simulation<D>>(so, std::vector<Material>{m.bed.material});
  add_box<D>(*to, m.bed.width_m, floor);
  const State<D>& s = from.state();
  for (const std::size_t i : bed_order(D, s.pos, m.bed))
    to->add_particle(s.position(i), s.radius[i], 0, s.velocity(i), s.angular_velocity(i), InertiaShape::sphere);
  to->initialize();
  return to;
}

template <int D>
SettledBed settle_in(const BedModel& m, SettledBed fill) {
  const BedSpec& b = m.bed;
  SimulationOptions so = m.sim;
  so.report_restitution = false;
  const double g = m.sim.gravity_m_s2;
  const double threshold = b.settle_energy_fraction * grain_mass(b.radius_m, b.material.density_kg_m3) * g * b.radius_m;
  double top = 0;
  for (std::size_t i = 0; i < fill.size(); ++i) top = std::max(top, fill.z(i) + fill.radius[i]);
  const double t_fall = std::sqrt(2.0 * top / g);
  // 1. The fill falls and comes to rest.
  auto sim = std::make_unique<Simulation<D>>(so, std::vector<Material>{b.material});
  add_box<D>(*sim, b.width_m, Drive{});
  add_grains<D>(*sim, fill);
  sim->initialize();
  double ke = INFINITY;
  if (!run_until_at_rest(*sim, b, threshold, t_fall, ke)) not_settled(*sim, b, threshold, ke, "the poured fill");
  double settle_time = sim->time();
  // 2. Compaction: the floor wiggles, s = A_c (1 - cos w_c t) (from rest to
  // rest in each period), for compaction_periods at Gamma_c = A_c w_c^2 / g,
  // then a fixed floor again until the grains are at rest.
  if (b.compaction_periods > 0) {
    DriveSpec ds;
    ds.kind = "wiggle";
    ds.amplitude_m = b.compaction_amplitude_m;
    ds.frequency_hz = compaction_frequency_hz(b, g);
    sim = continue_in(*sim, m, so, Drive(ds));
    sim->run(sim->steps_for(b.compaction_periods / ds.frequency_hz));
    settle_time += sim->time();
    sim = continue_in(*sim, m, so, Drive{});
    if (!run_until_at_rest(*sim, b, threshold, 0.0, ke)) not_settled(*sim, b, threshold, ke, "after the compaction");
    settle_time += sim->time();
  }
  SettledBed out;
  out.dimension = D;
  out.pos = sim->state().pos;
  out.radius = sim->state().radius;
  order_spatially(out, b);
  out.settle_time_s = settle_time;
  out.kinetic_energy_per_grain_j = ke;
  for (std::size_t i = 0; i < sim->size(); ++i)
    out.max_speed_m_s = std::max(out.max_speed_m_s, norm(sim->state().velocity(i)));
  return out;
}

}  // namespace

SettledBed settle_bed(const BedModel& m) {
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
  s = m.bed.dimension == 3 ? settle_in<3>(m, std::move(fill)) : settle_in<2>(m, std::move(fill));
  make_output_dir(m.cache_dir, "--cache-dir");
  write_file_atomically(path, cache_text(s, key));
  s.cache_file = path;
  s.from_cache = false;
  return s;
}

// --- settled-bed properties ----------------------------------------------------

double centre_of_mass_height(const SettledBed& s) {
  double mz = 0, mt = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double w = s.radius[i] * s.radius[i] * s.radius[i];
    mz += w * s.z(i);
    mt += w;
  }
  return mz / mt;
}

std::vector<std::size_t> top_layer(const SettledBed& s) {
  double top = -INFINITY;
  for (std::size_t i = 0; i < s.size(); ++i) top = std::max(top, s.z(i) + s.radius[i]);
  const double d = 2.0 * mean_radius(s);
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.z(i) + s.radius[i] >= top - d) out.push_back(i);
  return out;
}

double packing_fraction(const SettledBed& s, double width_m) {
  const int dim = s.dimension;
  const std::size_t n = s.size();
  const double d = 2.0 * mean_radius(s);
  double surface = 0;
  const std::vector<std::size_t> top = top_layer(s);
  for (std::size_t i : top) surface += s.z(i) + s.radius[i];
  surface /= static_cast<double>(top.size());
  const double lo = 2.0 * d, hi_x = width_m - 2.0 * d, hi_z = surface - 2.0 * d;
  if (!(hi_x > lo && hi_z > lo)) return kNaN;
  const double h = d / (dim == 2 ? 40.0 : 12.0);
  const auto nx = static_cast<std::int64_t>(std::floor((hi_x - lo) / h));
  const auto nz = static_cast<std::int64_t>(std::floor((hi_z - lo) / h));
  const std::int64_t ny = dim == 3 ? nx : 1;
  // Grains that reach into the window (the rest cannot cover a point).
  std::vector<std::size_t> near;
  for (std::size_t i = 0; i < n; ++i) {
    bool in = s.z(i) + s.radius[i] > lo && s.z(i) - s.radius[i] < hi_z;
    for (int a = 0; a < dim - 1; ++a) {
      const double x = s.pos[static_cast<std::size_t>(a) * n + i];
      in = in && x + s.radius[i] > lo && x - s.radius[i] < hi_x;
    }
    if (in) near.push_back(i);
  }
  std::int64_t inside = 0, total = 0;
  for (std::int64_t ix = 0; ix < nx; ++ix)
    for (std::int64_t iy = 0; iy < ny; ++iy)
      for (std::int64_t iz = 0; iz < nz; ++iz) {
        double p[3] = {lo + (static_cast<double>(ix) + 0.5) * h, lo + (static_cast<double>(iy) + 0.5) * h, 0};
        p[dim - 1] = lo + (static_cast<double>(iz) + 0.5) * h;
        ++total;
        for (std::size_t i : near) {
          double d2 = 0;
          for (int a = 0; a < dim; ++a) {
            const double dx = p[a] - s.pos[static_cast<std::size_t>(a) * n + i];
            d2 += dx * dx;
          }
          if (d2 < s.radius[i] * s.radius[i]) {
            ++inside;
            break;
          }
        }
      }
  return static_cast<double>(inside) / static_cast<double>(total);
}

// --- observables ---------------------------------------------------------------

template <int D>
double centre_of_mass_height(const Simulation<D>& sim) {
  const State<D>& s = sim.state();
  const double* z = s.pos.data() + static_cast<std::size_t>(D - 1) * s.n;
  double mz = 0, mt = 0;
  for (std::size_t i = 0; i < s.n; ++i) mz += s.mass[i] * z[i], mt += s.mass[i];
  return mz / mt;
}

template <int D>
double granular_temperature(const Simulation<D>& sim) {
  const State<D>& s = sim.state();
  const std::size_t n = s.n;
  double t = 0;
  for (int d = 0; d < D; ++d) {
    const double* v = s.vel.data() + static_cast<std::size_t>(d) * n;
    double mean = 0;
    for (std::size_t i = 0; i < n; ++i) mean += v[i];
    mean /= static_cast<double>(n);
    for (std::size_t i = 0; i < n; ++i) t += (v[i] - mean) * (v[i] - mean);
  }
  return t / (static_cast<double>(D) * static_cast<double>(n));
}

template <int D>
bool top_layer_airborne(const Simulation<D>& sim, const std::vector<std::size_t>& top, const std::vector<char>& in_top) {
  const State<D>& s = sim.state();
  const std::size_t n = s.n;
  const double* z = s.pos.data() + static_cast<std::size_t>(D - 1) * n;
  for (std::size_t i : top) {
    for (std::size_t w = 0; w < sim.walls().size(); ++w)
      if (sim.walls()[w].normal[D - 1] > 0.0 && sim.wall_overlap(i, w) > 0.0) return false;
    for (std::size_t j = 0; j < n; ++j)
      if (!in_top[j] && z[j] < z[i] && sim.overlap(i, j) > 0.0) return false;
  }
  return true;
}

template double centre_of_mass_height<2>(const Simulation<2>&);
template double centre_of_mass_height<3>(const Simulation<3>&);
template double granular_temperature<2>(const Simulation<2>&);
template double granular_temperature<3>(const Simulation<3>&);
template bool top_layer_airborne<2>(const Simulation<2>&, const std::vector<std::size_t>&, const std::vector<char>&);
template bool top_layer_airborne<3>(const Simulation<3>&, const std::vector<std::size_t>&, const std::vector<char>&);

// --- driven run ----------------------------------------------------------------

namespace {

template <int D>
BedRunResult run_bed_in(const BedModel& m, const SettledBed& settled, const Drive& drive, double duration_s,
                        const BedRunOptions& opt) {
  if (drive.kind() == DriveKind::chirp || drive.kind() == DriveKind::none)
    keyword_fail("drive.kind", drive.keyword(), "the bed needs a drive of constant frequency: sinusoid or wiggle");
  require_positive("--duration", duration_s, "s");
  if (opt.samples_per_period < 1)
    parameter_fail("samples_per_period", opt.samples_per_period, "", "must be an integer >= 1");
  if (settled.dimension != D || settled.size() != static_cast<std::size_t>(m.bed.grains))
    throw ParameterError("bed: the settled bed does not match the spec (dimension or grains)");
  SimulationOptions so = m.sim;
  so.report_restitution = so.report_restitution && opt.report_restitution;
  Simulation<D> sim(so, {m.bed.material});
  add_box<D>(sim, m.bed.width_m, drive);
  add_grains<D>(sim, settled);
  BedRunResult res;
  res.report = sim.initialize();
  res.settled_com_height_m = centre_of_mass_height(settled);
  const std::vector<std::size_t> top = top_layer(settled);
  std::vector<char> in_top(settled.size(), 0);
  for (std::size_t i : top) in_top[i] = 1;
  res.top_layer_grains = top.size();

  const double period = 1.0 / drive.frequency_hz(0.0);
  const double dt = sim.dt();
  const std::int64_t stride =
      std::max<std::int64_t>(1, std::llround(period / dt / static_cast<double>(opt.samples_per_period)));
  const std::int64_t frame_stride =
      opt.frame_every_s > 0 ? std::max<std::int64_t>(1, std::llround(opt.frame_every_s / dt)) : 0;
  const int periods_total = static_cast<int>(std::ceil(duration_s / period - 1e-9));
  res.periods.reserve(static_cast<std::size_t>(std::max(periods_total, 0)) + 1);

  // Accumulators of the period in progress (no allocation per step).
  BedPeriod cur;
  double sum_z = 0, sum_t = 0, sum_c = 0;
  int airborne = 0;
  auto start_period = [&](int k) {
    cur = BedPeriod{};
    cur.period = k;
    cur.t_start_s = k * period;
    cur.t_end_s = (k + 1) * period;
    sum_z = sum_t = sum_c = 0;
    airborne = 0;
  };
  auto close_period = [&] {
    if (cur.samples == 0) return;
    const double ns = cur.samples;
    cur.com_height_m = sum_z / ns;
    cur.expansion_m = cur.com_height_m - res.settled_com_height_m;
    cur.temperature_m2_s2 = sum_t / ns;
    cur.contacts = sum_c / ns;
    cur.airborne_fraction = airborne / ns;
    cur.envelope = drive.envelope(cur.t_end_s);
    res.periods.push_back(cur);
    if (opt.on_period) opt.on_period(cur);
  };
  start_period(0);
  if (frame_stride > 0 && opt.frame_sink) opt.frame_sink(capture_frame(sim));
  const std::int64_t steps = sim.steps_for(duration_s);
  // Observed only at the steps that sample or write a frame (run_every).
  const std::int64_t every = frame_stride > 0 && opt.frame_sink ? std::gcd(stride, frame_stride) : stride;
  sim.run_every(steps, every, [&](const Simulation<D>& s) {
    const std::int64_t k = s.step_count();
    if (frame_stride > 0 && opt.frame_sink && k % frame_stride == 0) opt.frame_sink(capture_frame(s));
    if (k % stride == 0) {
      const double t = s.time();
      const int p = static_cast<int>(std::floor(t / period));
      if (p != cur.period) {
        close_period();
        if (opt.cancel && opt.cancel->load(std::memory_order_relaxed)) {
          res.interrupted = true;
          return false;
        }
        start_period(p);
      }
      sum_z += centre_of_mass_height(s);
      sum_t += granular_temperature(s);
      sum_c += static_cast<double>(s.contact_count());
      airborne += top_layer_airborne(s, top, in_top) ? 1 : 0;
      ++cur.samples;
    }
    return true;
  });
  // The last period counts only if the run covered it (the sample at its end belongs to the next).
  if (!res.interrupted && sim.time() >= cur.t_end_s - 0.5 * dt) close_period();
  res.steps = sim.step_count();
  return res;
}

}  // namespace

BedRunResult run_bed(const BedModel& m, const SettledBed& settled, const Drive& drive, double duration_s,
                     const BedRunOptions& opt) {
  validate(m.bed);
  return m.bed.dimension == 3 ? run_bed_in<3>(m, settled, drive, duration_s, opt)
                              : run_bed_in<2>(m, settled, drive, duration_s, opt);
}

std::string bed_csv_row(const BedPeriod& p) {
  return fmt::format("{},{:.9g},{:.9g},{:.6g},{:.9g},{:.6g},{:.6g},{:.6g},{:.6g},{}", p.period, p.t_start_s, p.t_end_s,
                     p.envelope, p.com_height_m, p.expansion_m, p.temperature_m2_s2, p.airborne_fraction, p.contacts,
                     p.samples);
}

BedRunResult write_bed_series(const BedModel& m, const SettledBed& settled, const Drive& drive, double duration_s,
                              const std::filesystem::path& csv_path, BedRunOptions opt) {
  const auto tmp = csv_path.parent_path() / (csv_path.filename().string() + ".tmp");
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(tmp.c_str(), "w"), &std::fclose);
  if (!f) throw ParameterError(fmt::format("--out = {}: cannot write {}", csv_path.parent_path().string(), tmp.string()));
  std::fputs(kBedCsvHeader, f.get());
  std::fputc('\n', f.get());
  auto user = opt.on_period;
  std::string line;
  opt.on_period = [&](const BedPeriod& p) {
    line = bed_csv_row(p);
    line += '\n';
    std::fputs(line.c_str(), f.get());
    std::fflush(f.get());
    if (user) user(p);
  };
  BedRunResult r = run_bed(m, settled, drive, duration_s, opt);
  if (std::fflush(f.get()) != 0) throw std::runtime_error("writing the bed series failed (disk full?)");
  f.reset();
  std::filesystem::rename(tmp, csv_path);
  return r;
}

// --- onset -----------------------------------------------------------------------

void BedOnsetOptions::validate() const {
  require_positive("--fmin", fmin_hz, "Hz");
  require_positive("--fmax", fmax_hz, "Hz");
  if (!(fmin_hz < fmax_hz))
    throw ParameterError(fmt::format("--fmin = {:g} Hz, --fmax = {:g} Hz: fmin must be < fmax", fmin_hz, fmax_hz));
  require_positive("--scan-step", scan_step_hz, "Hz");
  require_positive("--tolerance", tolerance_hz, "Hz");
  require_positive("ramp_periods", ramp_periods, "periods");
  require_positive("observe_periods", observe_periods, "periods");
  if (!(airborne_threshold >= 0.0 && airborne_threshold < 1.0))
    parameter_fail("--airborne-threshold", airborne_threshold, "", "must be in [0, 1)");
  if (samples_per_period < 1) parameter_fail("samples_per_period", samples_per_period, "", "must be an integer >= 1");
}

ProtocolRun bed_protocol_run(const BedOnsetOptions& opt, double amplitude_m, double f) {
  DriveSpec d;
  d.kind = "sinusoid";
  d.amplitude_m = amplitude_m;
  d.frequency_hz = f;
  d.ramp_time_s = opt.ramp_periods / f;
  return {Drive(d), (opt.ramp_periods + opt.observe_periods) / f};
}

BedOnsetRun observe_bed(const BedModel& m, const SettledBed& settled, double amplitude_m, double f,
                        const BedOnsetOptions& opt) {
  const ProtocolRun pr = bed_protocol_run(opt, amplitude_m, f);
  BedRunOptions ro;
  ro.samples_per_period = opt.samples_per_period;
  ro.cancel = opt.cancel;
  ro.report_restitution = false;
  const BedRunResult r = run_bed(m, settled, pr.drive, pr.duration_s, ro);
  if (r.interrupted) throw Cancelled{};
  BedOnsetRun out;
  out.frequency_hz = f;
  out.steps = r.steps;
  // Observed periods: those that start after the envelope is complete.
  const double ramp_end = pr.drive.ramp_time_s();
  for (const BedPeriod& p : r.periods) {
    if (p.t_start_s < ramp_end - 1e-9 / f) continue;
    out.max_airborne_fraction = std::max(out.max_airborne_fraction, p.airborne_fraction);
    out.max_expansion_m = std::max(out.max_expansion_m, p.expansion_m);
    out.max_temperature_m2_s2 = std::max(out.max_temperature_m2_s2, p.temperature_m2_s2);
  }
  out.fluidized = out.max_airborne_fraction > opt.airborne_threshold;
  return out;
}

BedOnsetResult find_bed_onset(const BedModel& m, const SettledBed& settled, double amplitude_m,
                              const BedOnsetOptions& opt) {
  opt.validate();
  require_positive("--amplitude", amplitude_m, "m");
  BedOnsetResult res;
  res.amplitude_m = amplitude_m;
  auto at = [&](double f) {
    BedOnsetRun r = observe_bed(m, settled, amplitude_m, f, opt);
    res.runs.push_back(r);
    res.steps += r.steps;
    return r;
  };
  double lo = kNaN, hi = kNaN;
  for (int k = 0;; ++k) {
    const double f = std::min(opt.fmin_hz + k * opt.scan_step_hz, opt.fmax_hz);
    if (at(f).fluidized) {
      hi = f;
      break;
    }
    lo = f;
    if (f >= opt.fmax_hz) break;
  }
  if (std::isnan(hi)) {
    res.note = fmt::format("the top layer never became airborne up to fmax = {:g} Hz", opt.fmax_hz);
    return res;
  }
  if (std::isnan(lo)) {
    res.found = true;
    res.critical_frequency_hz = hi;
    res.note = fmt::format("already fluidized at fmin = {:g} Hz: the onset is at or below it", opt.fmin_hz);
  } else {
    while (hi - lo > opt.tolerance_hz) {
      const double mid = 0.5 * (lo + hi);
      if (at(mid).fluidized) hi = mid;
      else lo = mid;
    }
    res.found = true;
    res.critical_frequency_hz = hi;
    res.bracket_low_hz = lo;
  }
  res.gamma = drive_gamma(amplitude_m, res.critical_frequency_hz, m.sim.gravity_m_s2);
  return res;
}

std::string bed_onset_csv(const BedOnsetResult& r, double g_m_s2) {
  std::vector<BedOnsetRun> runs = r.runs;
  std::stable_sort(runs.begin(), runs.end(),
                   [](const BedOnsetRun& a, const BedOnsetRun& b) { return a.frequency_hz < b.frequency_hz; });
  std::string out = std::string(kBedOnsetCsvHeader) + "\n";
  for (const BedOnsetRun& run : runs)
    out += fmt::format("{:.9g},{:.9g},{},{:.6g},{:.6g},{:.6g},{}\n", run.frequency_hz,
                       drive_gamma(r.amplitude_m, run.frequency_hz, g_m_s2), run.fluidized ? 1 : 0, run.max_airborne_fraction, run.max_expansion_m,
                       run.max_temperature_m2_s2, run.steps);
  return out;
}

std::string rigid_bed_csv(double gamma_lo, double gamma_hi, int points) {
  if (!(gamma_lo >= 0.0 && gamma_hi <= 3.0 && gamma_lo < gamma_hi && points >= 2))
    throw std::invalid_argument(fmt::format("rigid_bed_csv: Gamma {:g} to {:g} in {} points (allowed: 0 <= lo < hi <= 3, "
                                            ">= 2 points)",
                                            gamma_lo, gamma_hi, points));
  std::string out = "gamma,flight_fraction\n";
  for (int k = 0; k < points; ++k) {
    const double gamma = k + 1 == points ? gamma_hi : gamma_lo + (gamma_hi - gamma_lo) * k / (points - 1);
    out += fmt::format("{:.9g},{:.9g}\n", gamma, rigid_bed_flight_fraction(gamma));
  }
  return out;
}

}  // namespace shakedem
