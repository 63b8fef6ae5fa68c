// The bed scenario (issue 6): N grains in a box (side walls, a floor that any
// drive can vibrate), filled by letting randomly placed grains settle under
// gravity. The settled state is cached on disk (named by a hash of everything
// that determines it), so a sweep settles once. Observables once per drive
// period; the onset of surface fluidization over frequency. docs/model.md,
// section "The bed scenario", gives the definitions.
//
// Geometry: the floor is the plane z = s(t) (z = axis D-1: y in 2D), wall 0;
// side walls at x = 0 and x = W (and y = 0, y = W in 3D: a square footprint).
// SI units throughout.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "shakedem/base/cache_home.hpp"
#include "shakedem/model/material.hpp"
#include "shakedem/engine/simulation.hpp"
#include "shakedem/observe/frame.hpp"
#include "shakedem/experiment/checkpoints.hpp"
#include "shakedem/experiment/bed/pictures.hpp"
#include "shakedem/experiment/column/onset.hpp"

namespace shakedem {

// Bump when the fill, the settling or the cache layout changes: old cache
// files then no longer match and are settled anew. (6: the pouring protocol,
// pour / compaction / relax / check.)
inline constexpr int kBedCacheFormat = 6;

// The largest bed one process takes (10^7 grains: some GB; see docs for beyond).
inline constexpr int kMaxBedGrains = 10000000;
// The most drive periods of one bed run or onset run: each is a row of
// bed.csv held in memory (--observe-periods 1e9 was std::bad_alloc, issue 33).
inline constexpr double kMaxBedPeriods = 1e6;
// The thinnest random fill: the grains are poured from a height of about
// their solid height / fill_fraction (1e-320 gave an infinite height).
inline constexpr double kMinFillFraction = 1e-3;

struct BedSpec {
  int dimension = 2;               // 2: discs in the x-y plane (y up); 3: spheres (z up)
  int grains = 100;                // N
  double radius_m = 5e-3;          // smallest radius R_min [m]
  double radius_max_m = 5e-3;      // radii uniform in [radius_m, radius_max_m]; equal: monodisperse [m]
  double width_m = 0.1;            // box side W along x (and y in 3D) [m]
  // The side walls: "box" (planes at 0 and W along x, and y in 3D) or, in 3D,
  // "cylinder" (a round container of diameter W about the vertical axis
  // through (W/2, W/2)).
  std::string container = "box";
  Material material{};             // the grains' (and walls') material
  std::uint64_t seed = 1;          // fill RNG (std::mt19937_64)
  // Random fill: grains placed without overlap in x in [R, W - R] (and y),
  // z in [R, H - R], H chosen so that the grains fill this solid fraction of
  // (W - 2 R_max)^(D-1) x (H - 2 R_max) (random sequential addition jams near
  // 0.55 in 2D and 0.38 in 3D: 0.3 leaves room).
  double fill_fraction = 0.3;
  // Settled when the translational kinetic energy per grain is
  // below settle_energy_fraction * m g R (m, R of a grain of radius radius_m),
  // checked every settle_check_s, and not before the free-fall time from the
  // top of the fill region, sqrt(2 H / g).
  double settle_energy_fraction = 1e-9;
  double settle_check_s = 1e-3;    // [s]
  double settle_max_time_s = 10.0; // no settling by then: SimulationError [s]
  // Compaction after the first settling (0 periods: none): the floor wiggles
  // s = A_c (1 - cos w_c t) for this many periods at Gamma_c = A_c w_c^2 / g,
  // then stays still until the grains are at rest again (same criterion).
  int compaction_periods = 20;
  double compaction_gamma = 2.0;          // Gamma_c [-], > 1
  double compaction_amplitude_m = 1e-3;   // A_c [m]
  // The pouring protocol (docs/model.md 16.1). Pour: cundall_strack (static
  // friction, with the scenario's mu, gamma_t and kappa) and background
  // damping pour_drag_per_s from the fill's free-fall time on, until at rest.
  // Relax (after the compaction, if any): the scenario's law with damping
  // relax_drag_per_s until at rest; a law without static friction
  // (haff_werner, frictionless) relaxes as frictionless, which has the same
  // equilibria (its tangential force vanishes at rest). Check: the scenario's
  // own law, no damping, at rest for at least check_time_s.
  double pour_drag_per_s = 10.0;   // [1/s]: a terminal speed g / c of about 1 m/s
  double relax_drag_per_s = 30.0;  // [1/s]: about critical for the gravity modes, 2 sqrt(g / d) = 31 1/s at d = 1 cm
  double check_time_s = 0.1;       // [s]
};

// Refuses a bad spec naming the key (ParameterError, exit 2).
void validate(const BedSpec& b);

// The bed and the engine settings (what a scenario describes).
struct BedModel {
  BedSpec bed{};
  SimulationOptions sim{};                            // dt, gravity, contact laws, threads
  std::filesystem::path cache_dir = default_cache_home().dir;  // settled beds (base/cache_home.hpp)
};

// The default bed: 2D, 100 steel discs of R = 5 mm (Hertz-Brilliantov +
// Haff-Werner, the paper's constants), W = 10 diameters, dt = 2e-6 s.
BedModel default_bed_model();

// The settled bed: what the cache holds.
struct SettledBed {
  int dimension = 2;
  std::vector<double> pos;     // component-major, pos[d * n + i] [m]
  std::vector<double> radius;  // [m]
  // Velocities [m/s] and spins [rad/s] at the end of settling (component-major
  // as pos; spins: 1 per grain in 2D, 3 in 3D), kept in the cache. A driven
  // run starts from the positions at rest (docs/model.md, section 16.1).
  std::vector<double> vel, angvel;
  double settle_time_s = 0;            // simulated settling time [s] (as when it was settled)
  double kinetic_energy_per_grain_j = 0;  // translational, at the end of settling [J]
  double max_speed_m_s = 0;            // largest grain speed at the end of settling [m/s]
  bool from_cache = false;             // loaded rather than settled now
  std::filesystem::path cache_file;
  std::size_t size() const { return radius.size(); }
  double z(std::size_t i) const { return pos[static_cast<std::size_t>(dimension - 1) * size() + i]; }
};

// The cache file name's hash: FNV-1a (64 bit) of a canonical text of the spec,
// the contact laws, dt, gravity, the integrator, the seed and kBedCacheFormat.
std::string bed_cache_key(const BedModel& m);
std::filesystem::path bed_cache_path(const BedModel& m);

// Where a settling is, for a progress line: handed out about every
// `every_s` seconds of wall time while a phase lasts.
struct SettleProgress {
  const char* phase = "";          // "pour", "compaction", "relax", "check"
  int phase_index = 0, phases = 0; // this phase's number (from 1) and how many there are
  double wall_s = 0;               // wall time since the settling began [s]
  double simulated_s = 0;          // simulated time of this phase so far [s]
  double phase_max_s = 0;          // its bound (settle_max_time_s, or the compaction's length) [s]
  double kinetic_energy_mgr = 0;   // translational kinetic energy per grain / (m g R) [-] (NaN: not measured)
  double threshold_mgr = 0;        // the settled criterion, settle_energy_fraction [-]
  double max_speed_m_s = 0;        // the fastest grain [m/s]
};
struct SettleReporter {
  std::function<void(const SettleProgress&)> report;  // empty: silent
  double every_s = 2.0;                                // [s] of wall time
  const std::atomic<bool>* cancel = nullptr;           // set -> Cancelled at the next check
};

// The settled bed of `m`: loaded from the cache if the file is there, else
// filled, settled and saved (temporary file + rename). Throws ParameterError
// for a bad spec or dt, SimulationError when it does not settle in time.
// The settling's compaction (bed.compaction_*) within the step and the
// settling's time: a ParameterError naming the keys, said before anything settles.
void check_compaction(const BedModel& m);
SettledBed settle_bed(const BedModel& m, const SettleReporter& progress = {});

// Random, non-overlapping initial placement (zero velocity): the same numbers
// on every platform (own mapping of the mt19937_64 bits to [0, 1)). The
// grains are then numbered in spatial order (engine/neighbor/spatial_order.hpp), as
// is the settled bed.
SettledBed random_fill(const BedSpec& b);

// --- properties of a settled bed ----------------------------------------------

// Mass-weighted mean z of the grains [m] (mass proportional to R^3).
double centre_of_mass_height(const SettledBed& s);
// Indices of the top layer: grains whose top z + R lies within one mean
// diameter of the highest top.
std::vector<std::size_t> top_layer(const SettledBed& s);
// Solid fraction (area in 2D, volume in 3D) in the window 2 mean diameters
// away from the side walls and the floor and 2 mean diameters below the mean
// top of the top layer: the fraction of a regular grid of points (spacing
// d / 40 in 2D, d / 12 in 3D) lying inside a grain. NaN if the bed is too small for a window.
// In a cylinder the window is the disc 2 mean diameters inside the wall.
double packing_fraction(const SettledBed& s, const BedSpec& b);
// A grain's solid measure: its area pi R^2 in 2D, its volume (4/3) pi R^3 in 3D [m^D].
inline double solid_measure(int dim, double r) {
  return dim == 2 ? std::numbers::pi * r * r : 4.0 / 3.0 * std::numbers::pi * r * r * r;
}
// The bed's depth in layers, F = N d^(D-1) / S [-]: the grains over the number
// one square-packed layer of mean diameter d = R_min + R_max holds on the
// floor of section S (W in 2D, W^2 for a box, pi W^2 / 4 for a cylinder);
// the number of layers of Eshuis et al., Phys. Fluids 19, 123301 (2007);
// rounded to 1e-9 (a label: 6 layers, not 5.999999999999999).
double layers(const BedSpec& b);
// Whether the horizontal point (x, y) [m] is at least `margin` [m] inside the
// container's side walls (the box's square or the cylinder's disc; 2D: x only).
bool inside_container(const BedSpec& b, double x, double y, double margin);

// --- observables of a running bed ---------------------------------------------

// Mass-weighted centre-of-mass height z_cm [m] (above z = 0, the floor's rest level).
template <int D>
double centre_of_mass_height(const Simulation<D>& sim);
// Granular temperature T = (1 / (D N)) sum_i |v_i - V_cm|^2 [m^2/s^2]: the
// variance of the grains' velocities per component (V_cm the mean velocity,
// unweighted; translational only).
template <int D>
double granular_temperature(const Simulation<D>& sim);
// Whether the top layer is airborne now: no grain of it touches (overlaps)
// the floor or a grain outside the layer whose centre is lower than its own.
// Contacts inside the layer and with the side walls do not hold it up.
// `in_top[i]`: grain i belongs to the layer (top lists them).
template <int D>
bool top_layer_airborne(const Simulation<D>& sim, const std::vector<std::size_t>& top, const std::vector<char>& in_top);

// One drive period's observables.
struct BedPeriod {
  int period = 0;                 // k: t in [k T, (k+1) T), T = 1 / f
  double t_start_s = 0, t_end_s = 0;
  double envelope = 0;            // drive envelope at the period's end [-]
  double com_height_m = 0;        // mean of z_cm over the samples [m]
  double expansion_m = 0;         // com_height_m - settled z_cm [m]
  double temperature_m2_s2 = 0;   // mean granular temperature [m^2/s^2]
  double airborne_fraction = 0;   // fraction of the samples with the top layer airborne [-]
  double contacts = 0;            // mean contact count (grain-grain + grain-wall) [-]
  int samples = 0;
};

struct BedRunOptions {
  int samples_per_period = 200;            // the observables are sampled every max(1, round(T / dt / this)) steps
  std::function<void(const BedPeriod&)> on_period;  // each completed period
  std::function<void(double)> on_sample;            // each sample: the simulated time [s] (progress within a period)
  double frame_every_s = 0;                // > 0: frames to frame_sink at this interval [s]
  std::function<void(const Frame&)> frame_sink;
  const std::atomic<bool>* cancel = nullptr;  // set -> the run stops after the period in progress is dropped
  bool report_restitution = true;          // StartupReport's restitution (theory; off in searches)
  // Pictures of the grains (experiment/bed/pictures.hpp): prepared and
  // filled by the run at observed steps, kept in its checkpoints.
  BedPictures* snapshots = nullptr;
  BedPictures* movie = nullptr;
  // Checkpoints (experiment/checkpoints.hpp): the periods so far and the one
  // in progress go in with the Simulation's records; resumed, the run goes on
  // from the checkpoint's step to duration_s (the total from t = 0), and the
  // periods closed before it are in the result but not handed to on_period.
  CheckpointPlan checkpoints{};
};

// The periods closed before a checkpoint's step (records bed.periods).
std::vector<BedPeriod> bed_periods_saved(const CheckpointReader& r);

struct BedRunResult {
  std::vector<BedPeriod> periods;
  std::int64_t steps = 0;
  bool interrupted = false;
  std::int64_t resumed_at_step = 0;  // 0: from the start
  int checkpoints = 0;               // written by this run
  StartupReport report{};
  double settled_com_height_m = 0;
  std::size_t top_layer_grains = 0;
};

// Drives the settled bed's floor with `drive` for `duration_s` from rest.
// The drive frequency must be constant (not a chirp): it defines the period.
BedRunResult run_bed(const BedModel& m, const SettledBed& settled, const Drive& drive, double duration_s,
                     const BedRunOptions& opt);

// `run --scenario bed`: DIR/bed.csv (one row per period, header with units),
// written to a temporary name and renamed at the end, also when interrupted.
inline constexpr const char* kBedCsvHeader =
    "period,t_start_s,t_end_s,envelope,com_height_m,expansion_m,granular_temperature_m2_s2,airborne_fraction,"
    "contacts_mean,samples";
std::string bed_csv_row(const BedPeriod& p);
// run_bed with each completed period appended to csv_path's temporary file at
// once; renamed to csv_path at the end (completed rows kept when interrupted).
BedRunResult write_bed_series(const BedModel& m, const SettledBed& settled, const Drive& drive, double duration_s,
                              const std::filesystem::path& csv_path, BedRunOptions opt);

// --- onset of surface fluidization ------------------------------------------

struct BedOnsetRun {
  double frequency_hz = 0;
  bool fluidized = false;
  double max_airborne_fraction = 0;  // over the observed periods
  double max_expansion_m = 0;        // over the observed periods [m]
  double max_temperature_m2_s2 = 0;  // [m^2/s^2]
  std::int64_t steps = 0;
};

struct BedOnsetOptions {
  double fmin_hz = 10.0, fmax_hz = 30.0;  // search range [Hz]
  double scan_step_hz = 2.0;              // upward scan step [Hz]
  double tolerance_hz = 0.1;              // bisection bracket width [Hz]
  double ramp_periods = 3.0;              // (1 - cos)/2 envelope length [periods]
  double observe_periods = 5.0;           // full-amplitude periods observed after it [periods]
  // fluidized: airborne_fraction > this in an observed period. 0.05: a loss of
  // support lasting 5 % of a period (10 of 200 samples), not a one-sample
  // flicker (with 0, one sample decided, and a bed settled with other round-off
  // flickered already at Gamma = 0.4; docs/model.md section 16.4).
  double airborne_threshold = 0.05;
  int samples_per_period = 200;
  const std::atomic<bool>* cancel = nullptr;  // set -> Cancelled
  std::function<void(const BedOnsetRun&)> on_run;  // each search run when it ends (progress)
  void validate() const;
};


struct BedOnsetResult {
  double amplitude_m = 0;
  bool found = false;
  double critical_frequency_hz = kNaN;  // lowest frequency seen fluidized [Hz]
  double bracket_low_hz = kNaN;         // highest frequency seen not fluidized below it [Hz]
  double gamma = kNaN;                  // A w_c^2 / g [-]
  std::vector<BedOnsetRun> runs;        // in the order run
  std::int64_t steps = 0;
  std::string note;
};

// Drive of a search run at f: A cos(w t) with the envelope over ramp_periods, and its length.
ProtocolRun bed_protocol_run(const BedOnsetOptions& opt, double amplitude_m, double frequency_hz);
BedOnsetRun observe_bed(const BedModel& m, const SettledBed& settled, double amplitude_m, double frequency_hz,
                        const BedOnsetOptions& opt);
// Scan up from fmin in scan_step, then bisect the first bracket to the tolerance
// (experiment/search.hpp, the search the column shares).
BedOnsetResult find_bed_onset(const BedModel& m, const SettledBed& settled, double amplitude_m,
                              const BedOnsetOptions& opt);

// `onset --scenario bed --out DIR`: DIR/bed_onset.csv, one row per search run
// in ascending frequency, Gamma = A w^2 / g with g [m/s^2] (header with units).
inline constexpr const char* kBedOnsetCsvHeader =
    "frequency_hz,gamma,fluidized,max_airborne_fraction,max_expansion_m,max_granular_temperature_m2_s2,steps";
std::string bed_onset_csv(const BedOnsetResult& r, double g_m_s2);
// DIR/rigid_bed.csv: the airborne fraction of a completely inelastic rigid
// body on the same drive (experiment/bed/rigid_bed.hpp) at `points` >= 2 values of
// Gamma from gamma_lo to gamma_hi, both within [0, 3]: "gamma,flight_fraction".
std::string rigid_bed_csv(double gamma_lo, double gamma_hi, int points);

}  // namespace shakedem
