// bench_bed: the 3D vibrated bed, timed (issue 6), the shakedem side of
// bench/compare-lammps-bed.sh.
//
//   bench_bed --grains 5184 --threads 1 --settle-steps 20000 --steps 5000 --dt 1e-7
//             [--read-lammps-data FILE] [--write-lammps-data FILE] [--write-final-data FILE]
//
// The bed: N steel spheres (R = 1 mm, 7700 kg/m^3, Y = 2.1e11 Pa, nu = 0.29),
// Hertz-Brilliantov normal force (A_d = 3e-6 s, clamped), Haff-Werner
// tangential force (gamma_t = 0.3 kg/s, mu = 0.5), gravity 9.81 m/s^2 along -z,
// in a square box [0, L]^2 of four fixed side walls on a floor z = s(t) driven
// as LAMMPS' wiggle, s = A (1 - cos(w t)) (A = 1 mm, f = 30 Hz: Gamma = 3.6).
// L = nx * 2.2 R with nx = round(sqrt(N / 9)): about 9 layers whatever N.
//
// Start: a loose cubic lattice, spacing 2.2 R (first layer at 1.1 R from the
// floor and the walls), each centre offset by a uniform random vector in
// [-0.05 R, 0.05 R]^3 (std::mt19937_64, --seed, default 20261214), zero
// velocities; or a state read from a LAMMPS data file (atom_style sphere,
// as written by write_data: Atoms and optional Velocities sections), which is
// how compare-lammps-bed.sh starts both engines from the same settled bed.
//
// Runs S steps untimed, then K steps timed with std::chrono::steady_clock, and
// prints one JSON line (cpu_ns_per_particle_step: the process CPU time of the
// same K steps, all threads summed). bytes_per_particle: the growth of the resident set
// (VmRSS, /proc/self/status) from before the Simulation is built to after the
// timed run, divided by N (everything the engine holds: state, integrator,
// Verlet list, wall lists, coefficients).
//
// Threads and the cell-list pair search are used when this build's
// SimulationOptions has the members `threads` and `pair_search` (detected at
// compile time below); otherwise --threads > 1 and --pair-search cell_list are
// refused with a message, and the pair search is all_pairs (O(N^2) per rebuild).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <numbers>
#include <random>
#include <ctime>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "shakedem/engine/simulation.hpp"
#include "shakedem/geometry/drive.hpp"
#include "shakedem/engine/neighbor/spatial_order.hpp"
#include "shakedem/geometry/wall.hpp"

namespace {

using namespace shakedem;
constexpr int D = 3;
using V = Vec<D>;

// Features of other branches, detected so that this file compiles before and after they land.
template <class O>
concept HasThreads = requires(O o) { o.threads = 2; };
template <class O>
concept HasAdaptiveThreads = requires(O o) { o.adaptive_threads = true; };
template <class S>
concept HasRebuildCount = requires(const S& s) { s.rebuild_count(); };
template <class O>
concept HasPairSearchOption = requires(O o) { o.pair_search = std::string("cell_list"); };
template <class O>
concept HasKernelIsa = requires(O o) { o.kernel_isa = std::string("auto"); };

struct Args {
  long grains = 5184;
  int threads = 1;
  long settle_steps = 20000;
  long steps = 5000;
  double dt = 1e-7;
  double amplitude = 1e-3;
  double frequency = 30.0;
  double radius = 1e-3;
  double typical_speed = 0.5;
  double friction = 0.5;            // mu
  double tangential_damping = 0.3;  // gamma_t [kg/s]
  std::uint64_t seed = 20261214;
  std::string integrator = "gear5";
  std::string pair_search;  // empty: cell_list if the build has it, else all_pairs
  std::string kernel_isa;   // empty: the build's default
  std::string normal = "hertz_brilliantov", tangential = "haff_werner";  // the laws (LAMMPS' deck: these)
  double stiffness = 25000.0;  // linear_dashpot: k [N/m] (Bizon's bed, examples/bizon1998.toml)
  double restitution = 0.7;    // linear_dashpot: e
  std::string drive = "wiggle";
  std::string read_data, write_data, write_final;
  int busy = 0;       // threads spinning beside the timed steps (another process taking cores)
  int adaptive = -1;  // SimulationOptions::adaptive_threads: 1 on, 0 off, -1 the build's default
  int tile_x = 1, tile_y = 1;  // --tile KX,KY: the bed repeated KX x KY times side by side (a larger bed)
  std::string order = "spatial";  // grain numbering: spatial (the bed scenario's) or shuffled (a mixed bed's)
};

[[noreturn]] void usage_fail(const std::string& msg) {
  std::cerr << "bench_bed: " << msg << "\n"
            << "usage: bench_bed [--grains N] [--threads T] [--settle-steps S] [--steps K] [--dt DT]\n"
               "                 [--amplitude M] [--frequency HZ] [--drive wiggle|sinusoid|none] [--seed U64]\n"
               "                 [--integrator gear5|velocity_verlet] [--pair-search cell_list|all_pairs]\n"
               "                 [--typical-speed M_S] [--friction MU] [--tangential-damping KG_S]\n"
               "                 [--read-lammps-data FILE] [--write-lammps-data FILE]\n"
               "                 [--busy K] [--adaptive 0|1]\n"
               "                 [--write-final-data FILE] [--tile KX,KY] [--order spatial|shuffled]\n"
               "                 [--kernel-isa auto|baseline|avx2|avx512]\n"
               "                 [--normal hertz_brilliantov|linear_dashpot] [--stiffness N_M] [--restitution E]\n"
               "                 [--tangential haff_werner|cundall_strack|frictionless]\n";
  std::exit(2);
}

Args parse(int argc, char** argv) {
  Args a;
  for (int k = 1; k < argc; ++k) {
    const std::string opt = argv[k];
    if (opt == "-h" || opt == "--help") usage_fail("the 3D vibrated-bed benchmark (see bench/RESULTS.md)");
    if (k + 1 >= argc) usage_fail(opt + " needs a value");
    const std::string val = argv[++k];
    try {
      std::size_t used = 0;
      auto whole = [&](std::size_t u) {
        if (u != val.size()) throw std::invalid_argument("trailing characters");
      };
      if (opt == "--grains") a.grains = std::stol(val, &used), whole(used);
      else if (opt == "--threads") a.threads = std::stoi(val, &used), whole(used);
      else if (opt == "--settle-steps") a.settle_steps = std::stol(val, &used), whole(used);
      else if (opt == "--steps") a.steps = std::stol(val, &used), whole(used);
      else if (opt == "--dt") a.dt = std::stod(val, &used), whole(used);
      else if (opt == "--amplitude") a.amplitude = std::stod(val, &used), whole(used);
      else if (opt == "--frequency") a.frequency = std::stod(val, &used), whole(used);
      else if (opt == "--typical-speed") a.typical_speed = std::stod(val, &used), whole(used);
      else if (opt == "--friction") a.friction = std::stod(val, &used), whole(used);
      else if (opt == "--tangential-damping") a.tangential_damping = std::stod(val, &used), whole(used);
      else if (opt == "--seed") a.seed = std::stoull(val, &used), whole(used);
      else if (opt == "--busy") a.busy = std::stoi(val, &used), whole(used);
      else if (opt == "--adaptive") a.adaptive = std::stoi(val, &used), whole(used);
      else if (opt == "--integrator") a.integrator = val;
      else if (opt == "--pair-search") a.pair_search = val;
      else if (opt == "--kernel-isa") a.kernel_isa = val;
      else if (opt == "--normal") a.normal = val;
      else if (opt == "--tangential") a.tangential = val;
      else if (opt == "--stiffness") a.stiffness = std::stod(val, &used), whole(used);
      else if (opt == "--restitution") a.restitution = std::stod(val, &used), whole(used);
      else if (opt == "--drive") a.drive = val;
      else if (opt == "--read-lammps-data") a.read_data = val;
      else if (opt == "--write-lammps-data") a.write_data = val;
      else if (opt == "--write-final-data") a.write_final = val;
      else if (opt == "--order") a.order = val;
      else if (opt == "--tile") {
        const auto comma = val.find(',');
        if (comma == std::string::npos) throw std::invalid_argument("no comma");
        a.tile_x = std::stoi(val.substr(0, comma), &used), whole(used + val.size() - comma);
        a.tile_y = std::stoi(val.substr(comma + 1), &used), whole(used + comma + 1);
      }
      else usage_fail("unknown option " + opt);
    } catch (const std::logic_error&) {
      usage_fail(opt + " = " + val + ": not a number of the right kind");
    }
  }
  if (a.grains < 1 && a.read_data.empty()) usage_fail("--grains must be >= 1");
  if (a.threads < 1) usage_fail("--threads must be >= 1");
  if (a.settle_steps < 0 || a.steps < 0) usage_fail("--settle-steps and --steps must be >= 0");
  if (!(a.dt > 0)) usage_fail("--dt must be > 0");
  if (a.busy < 0 || a.busy > 64) usage_fail("--busy must be in [0, 64]");
  if (a.adaptive < -1 || a.adaptive > 1) usage_fail("--adaptive must be 0 or 1");
  if (a.tile_x < 1 || a.tile_y < 1 || a.tile_x * a.tile_y > 100) usage_fail("--tile KX,KY: each >= 1, KX KY <= 100");
  if ((a.tile_x * a.tile_y > 1 || a.order != "spatial") && (!a.write_data.empty() || !a.write_final.empty()))
    usage_fail("--tile and --order shuffled time a bed; they write no data file");
  if (a.order != "spatial" && a.order != "shuffled") usage_fail("--order " + a.order + ": spatial or shuffled");
  return a;
}

struct Grain {
  V pos, vel;
  Vec<3> omega;
  long id = 0;  // the LAMMPS atom id (the lattice: k + 1)
};

struct Bed {
  int nx = 0;
  double side_m = 0;  // L: walls at x = 0, L and y = 0, L (y = 0, side_y_m when tiled)
  double side_y_m = 0;
  std::vector<Grain> grains;
};

// --tile: the bed and its copies shifted by multiples of L along x and y, in
// one box KX L x KY L (a grain at a former inner wall meets its neighbour
// tile's grain at the wall's own overlap: a contact like any other).
Bed tiled(Bed b, int kx, int ky) {
  const std::size_t n = b.grains.size();
  b.side_y_m = ky * b.side_m;
  b.grains.reserve(n * static_cast<std::size_t>(kx * ky));
  for (int ty = 0; ty < ky; ++ty)
    for (int tx = 0; tx < kx; ++tx) {
      if (tx == 0 && ty == 0) continue;
      for (std::size_t k = 0; k < n; ++k) {
        Grain g = b.grains[k];
        g.pos[0] += tx * b.side_m;
        g.pos[1] += ty * b.side_m;
        g.id += static_cast<long>(n) * (ty * kx + tx);
        b.grains.push_back(g);
      }
    }
  b.side_m *= kx;
  return b;
}

int side_count(long n) { return std::max(1, static_cast<int>(std::lround(std::sqrt(static_cast<double>(n) / 9.0)))); }

Bed lattice(const Args& a) {
  Bed b;
  b.nx = side_count(a.grains);
  const double h = 2.2 * a.radius;
  b.side_m = b.nx * h;
  std::mt19937_64 rng(a.seed);
  std::uniform_real_distribution<double> off(-0.05 * a.radius, 0.05 * a.radius);
  b.grains.reserve(static_cast<std::size_t>(a.grains));
  for (long k = 0; k < a.grains; ++k) {
    const long layer = k / (static_cast<long>(b.nx) * b.nx), in = k % (static_cast<long>(b.nx) * b.nx);
    const long ix = in % b.nx, iy = in / b.nx;
    Grain g{};
    g.pos[0] = (static_cast<double>(ix) + 0.5) * h;
    g.pos[1] = (static_cast<double>(iy) + 0.5) * h;
    g.pos[2] = (static_cast<double>(layer) + 0.5) * h;
    for (int d = 0; d < 3; ++d) g.pos[d] += off(rng);
    g.id = k + 1;
    b.grains.push_back(g);
  }
  return b;
}

// LAMMPS data file, atom_style sphere: "id type diameter density x y z" (+ image flags, ignored),
// "Velocities": "id vx vy vz wx wy wz". Grains are ordered by id.
Bed read_lammps(const Args& a) {
  std::ifstream in(a.read_data);
  if (!in) usage_fail("--read-lammps-data " + a.read_data + ": cannot open");
  std::map<long, Grain> by_id;
  std::string line, section;
  double xlo = 0, xhi = 0;
  std::getline(in, line);  // the first line of a LAMMPS data file is a title
  while (std::getline(in, line)) {
    const auto hash = line.find('#');
    const std::string body = line.substr(0, hash);
    std::istringstream ls(body);
    std::string w1;
    if (!(ls >> w1)) continue;
    if (w1 == "Atoms" || w1 == "Velocities") { section = w1; continue; }
    if (std::isalpha(static_cast<unsigned char>(w1[0]))) { section = "other"; continue; }
    if (section.empty()) {
      if (body.find("xlo xhi") != std::string::npos) { std::istringstream bs(body); bs >> xlo >> xhi; }
      continue;
    }
    std::istringstream rs(body);
    long id;
    rs >> id;
    if (section == "Atoms") {
      int type;
      double diam, dens;
      Grain& g = by_id[id];
      rs >> type >> diam >> dens >> g.pos[0] >> g.pos[1] >> g.pos[2];
      if (!rs) usage_fail("--read-lammps-data: bad Atoms line: " + line);
      if (std::abs(diam - 2 * a.radius) > 1e-12 * a.radius) usage_fail("--read-lammps-data: diameter is not 2 R");
    } else if (section == "Velocities") {
      Grain& g = by_id[id];
      rs >> g.vel[0] >> g.vel[1] >> g.vel[2] >> g.omega[0] >> g.omega[1] >> g.omega[2];
      if (!rs) usage_fail("--read-lammps-data: bad Velocities line: " + line);
    }
  }
  Bed b;
  for (auto& [id, g] : by_id) {
    g.id = id;
    b.grains.push_back(g);
  }
  if (b.grains.empty()) usage_fail("--read-lammps-data " + a.read_data + ": no atoms");
  b.nx = side_count(static_cast<long>(b.grains.size()));
  b.side_m = b.nx * 2.2 * a.radius;  // the walls of the bed the file was made from
  // The data files written below have the box [-1 mm, L + 1 mm] in x and y.
  if (xhi > xlo && std::abs((xhi - xlo) - (b.side_m + 2e-3)) > 1e-9)
    usage_fail("--read-lammps-data: box width does not match a bed of this many grains");
  return b;
}

// With sim: its grains (sim grain k is bed grain order[k]), under their ids.
void write_lammps(const std::string& file, const Bed& b, const Simulation<D>* sim, const Args& a, double density,
                  const std::vector<std::size_t>& order = {}) {
  std::ofstream out(file);
  if (!out) usage_fail("cannot write " + file);
  out.precision(17);
  const std::size_t n = sim ? sim->size() : b.grains.size();
  double ztop = 0;
  for (std::size_t i = 0; i < n; ++i)
    ztop = std::max(ztop, sim ? sim->state().position(i)[2] : b.grains[i].pos[2]);
  out << "shakedem bench_bed: " << n << " spheres R = " << a.radius << " m, box side " << b.side_m
      << " m, seed " << a.seed << "\n\n"
      << n << " atoms\n1 atom types\n\n"
      << -1e-3 << " " << b.side_m + 1e-3 << " xlo xhi\n"
      << -1e-3 << " " << b.side_m + 1e-3 << " ylo yhi\n"
      << -1e-3 - 2 * a.amplitude << " " << ztop + 10 * a.radius << " zlo zhi\n\nAtoms # sphere\n\n";
  for (std::size_t i = 0; i < n; ++i) {
    const V x = sim ? sim->state().position(i) : b.grains[i].pos;
    out << (sim ? b.grains[order[i]].id : b.grains[i].id) << " 1 " << 2 * a.radius << " " << density << " " << x[0] << " " << x[1] << " " << x[2] << "\n";
  }
  out << "\nVelocities\n\n";
  for (std::size_t i = 0; i < n; ++i) {
    const V v = sim ? sim->state().velocity(i) : b.grains[i].vel;
    const Vec<3> w = sim ? sim->state().angular_velocity(i) : b.grains[i].omega;
    out << (sim ? b.grains[order[i]].id : b.grains[i].id) << " " << v[0] << " " << v[1] << " " << v[2] << " " << w[0] << " " << w[1] << " " << w[2] << "\n";
  }
}

// CPU time of the whole process (all threads) [s]: on a shared machine the steadier figure.
double process_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

long rss_bytes() {
  std::ifstream in("/proc/self/status");
  std::string key;
  long kb = 0;
  while (in >> key) {
    if (key == "VmRSS:") {
      in >> kb;
      return kb * 1024;
    }
    in.ignore(1 << 12, '\n');
  }
  return 0;
}

// Packing fraction of the slab from 3 R above the floor's rest level to the median centre height:
// (centres in the slab) x (4/3) pi R^3 / (L^2 x thickness). The script computes the same for LAMMPS.
double packing_fraction(const Simulation<D>& sim, double side_x, double side_y, double r) {
  std::vector<double> z(sim.size());
  for (std::size_t i = 0; i < z.size(); ++i) z[i] = sim.state().position(i)[2];
  std::vector<double> s = z;
  std::nth_element(s.begin(), s.begin() + static_cast<long>(s.size() / 2), s.end());
  const double lo = 3 * r, hi = s[s.size() / 2];
  if (hi <= lo) return 0;
  const auto count = std::count_if(z.begin(), z.end(), [&](double v) { return v >= lo && v < hi; });
  return static_cast<double>(count) * 4.0 / 3.0 * std::numbers::pi * r * r * r / (side_x * side_y * (hi - lo));
}

// The options of other branches: the discarded branch of `if constexpr` is only
// checked when it depends on a template parameter, hence the template. Returns
// the pair search in use.
template <class O>
std::string apply_engine_options(O& opt, const Args& a) {
  std::string search = "all_pairs";
  if constexpr (HasPairSearchOption<O>) {
    opt.pair_search = a.pair_search.empty() ? "cell_list" : a.pair_search;
    search = opt.pair_search;
  } else if (!a.pair_search.empty() && a.pair_search != "all_pairs") {
    usage_fail("--pair-search " + a.pair_search + ": this build's SimulationOptions has no pair_search (all_pairs only)");
  }
  if constexpr (HasKernelIsa<O>) {
    if (!a.kernel_isa.empty()) opt.kernel_isa = a.kernel_isa;
  } else if (!a.kernel_isa.empty()) {
    usage_fail("--kernel-isa " + a.kernel_isa + ": this build's SimulationOptions has no kernel_isa");
  }
  if constexpr (HasThreads<O>) {
    opt.threads = a.threads;
  } else if (a.threads != 1) {
    usage_fail("--threads " + std::to_string(a.threads) + ": this build's SimulationOptions has no threads (1 only)");
  }
  if constexpr (HasAdaptiveThreads<O>) {
    if (a.adaptive >= 0) opt.adaptive_threads = a.adaptive == 1;
  } else if (a.adaptive == 1) {
    usage_fail("--adaptive 1: this build's SimulationOptions has no adaptive_threads");
  }
  return search;
}

}  // namespace

int main(int argc, char** argv) try {
  const Args a = parse(argc, argv);
  const Material steel{"steel", 210e9, 0.29, 7700.0};
  Bed bed = a.read_data.empty() ? lattice(a) : read_lammps(a);
  bed.side_y_m = bed.side_m;
  if (!a.write_data.empty()) write_lammps(a.write_data, bed, nullptr, a, steel.density_kg_m3);
  if (a.tile_x * a.tile_y > 1) bed = tiled(std::move(bed), a.tile_x, a.tile_y);

  SimulationOptions opt;
  opt.dt_s = a.dt;
  opt.gravity_m_s2 = 9.81;
  opt.contact.normal = a.normal;
  opt.contact.dissipation_s = 3e-6;
  opt.contact.stiffness_n_m = a.stiffness;
  opt.contact.restitution = a.restitution;
  opt.contact.clamp_attractive = true;
  opt.contact.tangential = a.tangential;
  opt.contact.tangential_damping_kg_s = a.tangential_damping;
  opt.contact.friction = a.friction;
  opt.integrator = a.integrator;
  opt.typical_speed_m_s = a.typical_speed;
  opt.skin_fraction = 0.2;  // skin 0.2 R: LAMMPS gets `neighbor 0.2R bin`
  opt.report_restitution = false;
  const std::string search = apply_engine_options(opt, a);

  const long rss0 = rss_bytes();
  Simulation<D> sim(opt, {steel});
  // Numbered in spatial order (engine/neighbor/spatial_order.hpp), as the bed
  // scenario numbers its grains (LAMMPS sorts its atoms spatially too, by
  // default every 1000 steps), not in the files' id order; the final data
  // file gives every grain its id again.
  std::vector<double> pos0(3 * bed.grains.size());
  for (std::size_t i = 0; i < bed.grains.size(); ++i)
    for (int d = 0; d < 3; ++d) pos0[static_cast<std::size_t>(d) * bed.grains.size() + i] = bed.grains[i].pos[d];
  std::vector<std::size_t> order = spatial_order(3, pos0, 2.0 * a.radius);
  if (a.order == "shuffled") {  // a bed whose grains have mixed since they were numbered
    std::mt19937_64 rng(a.seed);
    for (std::size_t k = order.size(); k > 1; --k) std::swap(order[k - 1], order[rng() % k]);
  }
  for (const std::size_t i : order) {
    const Grain& g = bed.grains[i];
    sim.add_particle(g.pos, a.radius, 0, g.vel, g.omega, InertiaShape::sphere);
  }
  DriveSpec ds;
  ds.kind = a.drive;
  ds.amplitude_m = a.amplitude;
  ds.frequency_hz = a.frequency;
  sim.add_wall(horizontal_plate<D>("floor", 0.0, Drive(ds)));
  sim.add_wall(side_wall<D>("x0", 0, 0.0, +1.0));
  sim.add_wall(side_wall<D>("x1", 0, bed.side_m, -1.0));
  sim.add_wall(side_wall<D>("y0", 1, 0.0, +1.0));
  sim.add_wall(side_wall<D>("y1", 1, bed.side_y_m, -1.0));
  const auto t_init = std::chrono::steady_clock::now();
  const StartupReport rep = sim.initialize();
  const double init_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_init).count();

  const auto t_settle = std::chrono::steady_clock::now();
  sim.run(a.settle_steps);
  const double settle_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_settle).count();
  const auto rebuilds = [&sim]() -> long {
    if constexpr (HasRebuildCount<Simulation<D>>) return static_cast<long>(sim.rebuild_count());
    else return -1;
  };
  const long rebuilds0 = rebuilds();
  // --busy: threads that only compute, as another process taking cores would.
  std::atomic<bool> stop{false};
  std::vector<std::thread> spinners;
  for (int k = 0; k < a.busy; ++k)
    spinners.emplace_back([&stop] {
      volatile double x = 1.0;
      while (!stop.load(std::memory_order_relaxed)) x = x * 1.0000001 + 1e-9;
    });
  const double cpu0 = process_cpu_s();
  const auto t0 = std::chrono::steady_clock::now();
  sim.run(a.steps);
  const double timed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu_s = process_cpu_s() - cpu0;
  stop = true;
  for (auto& t : spinners) t.join();
  const auto in_use = [&sim]() -> int {
    if constexpr (HasAdaptiveThreads<SimulationOptions>) return sim.threads_in_use() ? sim.threads() : 1;
    else return sim.threads();
  };
  long probes = -1, windows = -1;  // the thread governor's, over the whole run
  if constexpr (HasAdaptiveThreads<SimulationOptions>) {
    probes = static_cast<long>(sim.thread_governor().probes());
    windows = static_cast<long>(sim.thread_governor().windows());
  }
  const long rss1 = rss_bytes();
  if (!a.write_final.empty()) write_lammps(a.write_final, bed, &sim, a, steel.density_kg_m3, order);

  const double n = static_cast<double>(sim.size());
  double zmax = -INFINITY, zmin = INFINITY;
  std::size_t outside = 0;
  for (std::size_t i = 0; i < sim.size(); ++i) {
    const V x = sim.state().position(i);
    zmax = std::max(zmax, x[2]), zmin = std::min(zmin, x[2]);
    if (x[0] < 0 || x[0] > bed.side_m || x[1] < 0 || x[1] > bed.side_y_m || x[2] < -2 * a.amplitude) ++outside;
  }
  std::string shares = "[";  // the blocks' final shares of the work (rebalance moves them by measured speed)
  for (const double x : sim.block_shares()) {
    if (shares.size() > 1) shares += ',';
    shares += std::to_string(x);
  }
  shares += "]";
  std::printf(
      "{\"grains\":%zu,\"threads\":%d,\"threads_in_use_at_end\":%d,\"busy\":%d,\"adaptive\":%d,\"governor_probes\":%ld,\"governor_windows\":%ld,\"steps\":%ld,\"settle_steps\":%ld,\"dt_s\":%g,\"ns_per_particle_step\":%.2f,"
      "\"cpu_ns_per_particle_step\":%.2f,"
      "\"contacts\":%zu,\"contacts_per_particle\":%.3f,\"boundary_pairs\":%zu,\"block_shares\":%s,\"rebuilds_timed\":%ld,\"bytes_per_particle\":%.0f,\"pair_search\":\"%s\","
      "\"integrator\":\"%s\",\"box_side_m\":%.6g,\"packing_fraction\":%.4f,\"z_min_m\":%.6g,\"z_max_m\":%.6g,"
      "\"outside_box\":%zu,\"max_overlap_fraction\":%.3g,\"dt_over_contact_time\":%.3g,\"dt_over_damping_time\":%.3g,"
      "\"init_s\":%.3f,\"settle_s\":%.3f,\"timed_s\":%.3f,"
      "\"radius_m\":%.17g,\"density_kg_m3\":%.17g,\"young_pa\":%.17g,\"poisson\":%.17g,\"dissipation_s\":%.17g,"
      "\"tangential_damping_kg_s\":%.17g,\"friction\":%.17g,\"gravity_m_s2\":%.17g,\"drive\":\"%s\","
      "\"amplitude_m\":%.17g,\"frequency_hz\":%.17g,\"skin_m\":%.17g,\"normal\":\"%s\",\"tangential\":\"%s\"}\n",
      sim.size(), a.threads, in_use(), a.busy, a.adaptive, probes, windows, a.steps, a.settle_steps, a.dt,
      a.steps > 0 ? timed_s * 1e9 / (static_cast<double>(a.steps) * n) : 0.0,
      a.steps > 0 ? cpu_s * 1e9 / (static_cast<double>(a.steps) * n) : 0.0, sim.contact_count(),
      static_cast<double>(sim.contact_count()) / n, sim.boundary_pairs(), shares.c_str(), rebuilds() - rebuilds0, static_cast<double>(rss1 - rss0) / n, search.c_str(),
      a.integrator.c_str(), bed.side_m, packing_fraction(sim, bed.side_m, bed.side_y_m, a.radius), zmin, zmax, outside,
      sim.max_overlap_fraction_seen(), rep.dt_over_contact_time, rep.dt_over_damping_time, init_s, settle_s,
      timed_s, a.radius, steel.density_kg_m3, steel.young_pa, steel.poisson, opt.contact.dissipation_s,
      opt.contact.tangential_damping_kg_s, opt.contact.friction, opt.gravity_m_s2, a.drive.c_str(), a.amplitude,
      a.frequency, opt.skin_fraction * a.radius, opt.contact.normal.c_str(), opt.contact.tangential.c_str());
  return outside == 0 ? 0 : 1;
} catch (const std::exception& e) {
  std::cerr << "bench_bed: " << e.what() << "\n";
  return 2;
}
