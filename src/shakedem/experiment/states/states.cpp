#include "shakedem/experiment/states/states.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <numbers>

#include "shakedem/engine/simulation.hpp"
#include "shakedem/experiment/bed/box.hpp"
#include "shakedem/experiment/column/column.hpp"
#include "shakedem/experiment/column/onset.hpp"
#include "shakedem/experiment/states/inelastic_ball.hpp"
#include "shakedem/observe/height_field.hpp"

namespace shakedem {

void validate(const StatesOptions& o) {
  require_non_negative("--ramp-periods", o.ramp_periods, "drive periods");
  if (o.ramp_periods > 0.0 && o.ramp_periods < kMinRampPeriods)  // 0: an abrupt start, as asked
    parameter_fail("--ramp-periods", o.ramp_periods, "drive periods",
                   fmt::format("must be 0 (an abrupt start) or >= {:g} ({})", kMinRampPeriods, kMinRampReason));
  if (o.transient_periods < 0 || o.transient_periods > 100000)
    parameter_fail("--transient-periods", o.transient_periods, "drive periods", "must be an integer in [0, 100000]");
  if (o.observe_periods < 4 || o.observe_periods > 100000 || o.observe_periods % 4 != 0)
    parameter_fail("--observe-periods", o.observe_periods, "drive periods",
                   "must be a multiple of 4 in [4, 100000] (the spectrum's f/4 bin)");
  if (o.samples_per_period < 8 || o.samples_per_period > 100000)
    parameter_fail("samples_per_period", o.samples_per_period, "", "must be an integer in [8, 100000]");
  if (!(o.ramp_periods <= 1e6)) parameter_fail("--ramp-periods", o.ramp_periods, "drive periods", "must be in [0, 1e6]");
  if (std::ceil(o.ramp_periods) + o.transient_periods < 1)
    throw ParameterError("--ramp-periods, --transient-periods: at least one drive period must pass before the "
                         "observed ones (the first observed period starts half a period before its phase 0)");
  if (o.ball_periods < 1) parameter_fail("ball_periods", o.ball_periods, "drive periods", "must be >= 1");
  if (o.stress_samples_per_period < 0 || o.stress_samples_per_period > o.samples_per_period)
    parameter_fail("--stress-samples", o.stress_samples_per_period, "per drive period",
                   fmt::format("must be an integer in [0, {}] (the samples per period)", o.samples_per_period));
  if (o.field_phases < 1 || o.field_phases > 64)
    parameter_fail("field_phases", o.field_phases, "", "must be an integer in [1, 64]");
}

void add_inelastic_ball(StatePoint& p, const StatesOptions& o) {
  // Its transient: ball_periods, and never fewer than 336 before the observed window.
  const int periods = std::max(o.ball_periods, o.observe_periods + 336);
  const InelasticBallRun ball = inelastic_ball_run(p.gamma, periods, o.samples_per_period);
  p.ball_takeoff_phase_rad.assign(ball.takeoff_phase_rad.end() - o.observe_periods, ball.takeoff_phase_rad.end());
  double airborne = 0;
  for (auto it = ball.airborne_fraction.end() - o.observe_periods; it != ball.airborne_fraction.end(); ++it) airborne += *it;
  // Its height over the same window, against time in drive periods.
  std::vector<std::pair<double, double>> height;
  const std::size_t first = ball.height.size() - static_cast<std::size_t>(o.observe_periods * o.samples_per_period);
  for (std::size_t j = first; j < ball.height.size(); ++j)
    height.emplace_back(static_cast<double>(j) / o.samples_per_period, ball.height[j]);
  p.ball = classify_motion(height, 1.0, o.observe_periods, p.ball_takeoff_phase_rad, airborne / o.observe_periods);
}

namespace {

// The part of a grain of radius r below height y of its centre: the disc's
// area, r^2 asin(y/r) + y sqrt(r^2 - y^2) + pi r^2 / 2 (2D), or the ball's
// volume, pi (r^2 y - y^3 / 3) + 2 pi r^3 / 3 (3D), for y in [-r, r] [m^D].
template <int D>
double below(double y, double r) {
  y = std::clamp(y, -r, r);
  if constexpr (D == 2)
    return r * r * std::asin(y / r) + y * std::sqrt(std::max(0.0, r * r - y * y)) + 0.5 * std::numbers::pi * r * r;
  else
    return std::numbers::pi * (r * r * y - y * y * y / 3.0) + 2.0 / 3.0 * std::numbers::pi * r * r * r;
}

// A grain whose centre is h above the floor, its area (volume) shared out
// exactly among the bins of height `bin` it spans.
template <int D>
void add_grain(std::vector<double>& profile, double h, double r, double bin) {
  const double lo = std::max(0.0, h - r), hi = h + r;
  if (!(hi > 0.0)) return;
  const auto k0 = static_cast<std::size_t>(lo / bin);
  for (std::size_t k = k0; k < profile.size() && static_cast<double>(k) * bin < hi; ++k) {
    const double a = static_cast<double>(k) * bin - h, b = a + bin;
    profile[k] += below<D>(b, r) - below<D>(a, r);
  }
}

// What the driven simulation `sim` does over the observed periods, into p.
// floor_candidates: the grains that may touch the floor (wall 0); profile_bin_m
// > 0: the packing profile in bins of that height, over a box of cross-section
// `section` (W in 2D, W^2 in 3D) [m^(D-1)].
template <int D>
void observe(Simulation<D>& sim, double frequency_hz, const StatesOptions& o, StatePoint& p,
             const std::vector<std::size_t>& floor_candidates, double profile_bin_m, double section,
             const FieldGrid* grid = nullptr) {
  const double period = 1.0 / frequency_hz, w = 2.0 * std::numbers::pi * frequency_hz;
  // The observed window: periods k0 .. k0 + P - 1, period k spanning phases
  // [2 pi k - pi, 2 pi k + pi): from t = (k0 - 1/2) T.
  const auto k0 = static_cast<std::int64_t>(std::ceil(o.ramp_periods)) + o.transient_periods;
  const double t_observe = (static_cast<double>(k0) - 0.5) * period;
  const std::int64_t steps = sim.steps_until(t_observe + o.observe_periods * period, "the run's length");
  const std::int64_t sample_every =
      std::max<std::int64_t>(1, std::llround(period / sim.dt() / static_cast<double>(o.samples_per_period)));

  p.takeoff_phase_rad.assign(static_cast<std::size_t>(o.observe_periods), NAN);
  std::vector<std::pair<double, double>> samples;  // (t, z_cm) of the observed window
  samples.reserve(static_cast<std::size_t>(o.observe_periods * o.samples_per_period + 16));
  constexpr std::size_t kMaxBins = 400;
  // The packing profile per phase bin (their sum: the time average) and its sample counts.
  const std::size_t phase_bins = profile_bin_m > 0 || grid ? static_cast<std::size_t>(o.field_phases) : 0;
  std::vector<std::vector<double>> profiles(profile_bin_m > 0 ? phase_bins : 0, std::vector<double>(kMaxBins, 0.0));
  std::vector<std::int64_t> profile_samples(profiles.size(), 0);
  std::vector<double> now(profiles.empty() ? 0 : kMaxBins, 0.0);  // a sample's own profile [m^D]
  ProfileSamples own;                                               // the verdict's measures
  std::int64_t observed_steps = 0, airborne_steps = 0;
  // The fields: time-averaged and per phase bin (grid != nullptr, beds).
  FieldSums mean_sums;
  std::vector<FieldSums> phase_sums(grid ? static_cast<std::size_t>(o.field_phases) : 0);
  std::vector<double> weights;
  const std::int64_t stress_every =
      o.stress_samples_per_period > 0 ? std::max(1, o.samples_per_period / o.stress_samples_per_period) : 0;
  std::int64_t field_samples = 0;
  // The height profile per observed period (undulations): columns one mean diameter wide
  // across x; in 3D also across y, after them (the box and the cylinder both span [0, W]).
  std::vector<std::vector<double>> heights;  // per observed period (empty: none sampled)
  std::int64_t last_profile_period = -1;
  std::vector<double> column_measure;  // the grains' area (volume) in each column at a profile [m^D]
  const std::size_t columns = grid ? std::max<std::size_t>(1, (grid->nx - 1) / 2) : 0;
  const double column_w = grid ? static_cast<double>(grid->nx - 1) * grid->h / static_cast<double>(columns) : 0.0;
  const std::size_t cells = D == 3 ? 2 * columns : columns;
  // The running sums at the start of each block of whole periods and at the
  // end (classify_convection's noise); copied in place, not allocated, in the loop.
  const int flow_blocks = std::min(kFlowBlocks, o.observe_periods);
  std::vector<FieldSums> block_starts(grid ? static_cast<std::size_t>(flow_blocks) + 1 : 0);
  int block_now = -1;
  if (grid) {
    heights.assign(static_cast<std::size_t>(o.observe_periods), std::vector<double>(cells, 0.0));
    column_measure.assign(cells, 0.0);
    mean_sums.resize(grid->nx * grid->nz);
    for (FieldSums& f : block_starts) f.resize(grid->nx * grid->nz);
    for (FieldSums& f : phase_sums) f.resize(grid->nx * grid->nz);
    weights.reserve(64);
  }
  // 3D: the surface height field at the first sample of each quarter of every observed period.
  HeightGrid hgrid;
  std::vector<std::vector<std::vector<double>>> hfields;  // [quarter][observed period][cell]
  std::vector<double> hweight, volume, z_above;
  std::vector<std::int64_t> hfield_period(kPatternPhases, -1);
  if (D == 3 && grid) {
    hgrid.n = std::max<std::size_t>(2, static_cast<std::size_t>(std::floor(static_cast<double>(grid->nx - 1) * grid->h / profile_bin_m)));
    hgrid.cell_m = static_cast<double>(grid->nx - 1) * grid->h / static_cast<double>(hgrid.n);
    hfields.assign(kPatternPhases, std::vector<std::vector<double>>(static_cast<std::size_t>(o.observe_periods),
                                                                    std::vector<double>(hgrid.cells(), 0.0)));
    hweight.assign(hgrid.cells(), 0.0);
    z_above.assign(sim.state().n, 0.0);
    volume.resize(sim.state().n);
    for (std::size_t i = 0; i < volume.size(); ++i) volume[i] = solid_measure(3, sim.state().radius[i]);
  }
  std::vector<double> longest(static_cast<std::size_t>(o.observe_periods), 0.0);  // per period [s]
  const double min_flight = o.min_flight_periods * period;
  bool in_contact = true;
  double flight_start = 0;
  const State<D>& s = sim.state();
  const std::size_t n = s.n;
  // A flight [t_start, t_end): its window's take-off if long enough and the window's longest.
  const auto flight = [&](double t_start, double t_end) {
    const double phase = w * t_start;
    const auto k = static_cast<std::int64_t>(std::floor((phase + std::numbers::pi) / (2.0 * std::numbers::pi)));
    const std::int64_t j = k - k0;
    const double length = t_end - t_start;
    if (j < 0 || j >= o.observe_periods || length < min_flight) return;
    if (length > longest[static_cast<std::size_t>(j)]) {
      longest[static_cast<std::size_t>(j)] = length;
      p.takeoff_phase_rad[static_cast<std::size_t>(j)] = phase - 2.0 * std::numbers::pi * static_cast<double>(k);
    }
  };
  bool cancelled = false;
  sim.run(steps, [&](const Simulation<D>& sm) {
    if (o.cancel && o.cancel->load(std::memory_order_relaxed)) return !(cancelled = true);
    const double t = sm.time();
    const double level = sm.wall_level(0, t);
    const double* z = s.pos.data() + static_cast<std::size_t>(D - 1) * n;
    bool contact = false;
    for (std::size_t i : floor_candidates)
      if (z[i] - s.radius[i] < level && sm.wall_normal_force(i, 0) > 0.0) {
        contact = true;
        break;
      }
    if (in_contact && !contact) flight_start = t;
    if (!in_contact && contact) flight(flight_start, t);
    in_contact = contact;
    if (t < t_observe) return true;
    ++observed_steps;
    airborne_steps += !contact;
    if (sm.step_count() % sample_every != 0) return true;
    double zc = 0, mass = 0;
    for (std::size_t i = 0; i < n; ++i) zc += s.mass[i] * z[i], mass += s.mass[i];
    samples.emplace_back(t, zc / mass);
    const double phase = std::remainder(w * t, 2.0 * std::numbers::pi);  // [-pi, pi]
    const std::size_t bin =
        phase_bins == 0 ? 0
                        : std::min<std::size_t>(phase_bins - 1,
                                                static_cast<std::size_t>((phase + std::numbers::pi) /
                                                                         (2.0 * std::numbers::pi) *
                                                                         static_cast<double>(phase_bins)));
    if (!profiles.empty()) {
      ++profile_samples[bin];
      std::fill(now.begin(), now.end(), 0.0);
      for (std::size_t i = 0; i < n; ++i) add_grain<D>(now, z[i] - level, s.radius[i], profile_bin_m);
      own.add(now, 1.0 / (section * profile_bin_m));
      for (std::size_t k = 0; k < kMaxBins; ++k) profiles[bin][k] += now[k];
    }
    if (grid) {
      const auto period_k = static_cast<std::int64_t>(std::floor((w * t + std::numbers::pi) / (2.0 * std::numbers::pi)));
      const std::int64_t observed_period = period_k - k0;
      const auto block = static_cast<int>(std::clamp<std::int64_t>(observed_period, 0, o.observe_periods - 1) *
                                          flow_blocks / o.observe_periods);
      while (block_now < block) block_starts[static_cast<std::size_t>(++block_now)] = mean_sums;
      FieldSums& ps = phase_sums[bin];
      const double* vz = s.vel.data() + static_cast<std::size_t>(D - 1) * n;
      for (std::size_t i = 0; i < n; ++i) {
        add_to_fields(mean_sums, &ps, *grid, s.mass[i], s.pos[i], z[i] - level, s.vel[i], vz[i], weights);
      }
      ++mean_sums.samples;
      ++ps.samples;
      if (stress_every > 0 && field_samples++ % stress_every == 0) {
        sm.for_each_contact([&](std::size_t i, std::size_t, const Vec<D>& f, const Vec<D>& branch) {
          add_contact_to_stress(mean_sums, &ps, *grid, f[0], f[D - 1], s.pos[i], z[i] - level, branch[0],
                                branch[D - 1], weights);
        });
        ++mean_sums.stress_samples;
        ++ps.stress_samples;
      }
      // The first sample of each quarter of each observed period: the surface height field.
      const auto quarter = static_cast<std::size_t>(std::clamp(
          std::floor((phase + std::numbers::pi) / (0.5 * std::numbers::pi)), 0.0, kPatternPhases - 1.0));
      if (!hfields.empty() && observed_period >= 0 && observed_period < o.observe_periods &&
          hfield_period[quarter] != observed_period) {
        hfield_period[quarter] = observed_period;
        for (std::size_t i = 0; i < n; ++i) z_above[i] = z[i] - level;
        height_field(hgrid, n, s.pos.data(), s.pos.data() + n, z_above.data(), volume.data(),
                     hfields[quarter][static_cast<std::size_t>(observed_period)], hweight);
      }
      // The first sample from phase 0 on of each observed period: the height profile.
      if (phase >= 0.0 && period_k != last_profile_period && period_k >= k0 && period_k - k0 < o.observe_periods) {
        last_profile_period = period_k;
        std::vector<double>& h = heights[static_cast<std::size_t>(period_k - k0)];
        std::fill(h.begin(), h.end(), 0.0);
        std::fill(column_measure.begin(), column_measure.end(), 0.0);
        // Each grain's area (volume) split exactly among the columns across x (and y).
        for (int axis = 0; axis < (D == 3 ? 2 : 1); ++axis)
          for (std::size_t i = 0; i < n; ++i) {
            const double x = s.pos[static_cast<std::size_t>(axis) * n + i], r = s.radius[i];
            const std::size_t first = static_cast<std::size_t>(axis) * columns;
            const auto j0 =
                static_cast<std::size_t>(std::clamp((x - r) / column_w, 0.0, static_cast<double>(columns) - 1.0));
            for (std::size_t j = j0; j < columns && static_cast<double>(j) * column_w < x + r; ++j) {
              const double part =
                  below<D>(static_cast<double>(j + 1) * column_w - x, r) - below<D>(static_cast<double>(j) * column_w - x, r);
              column_measure[first + j] += part;
              h[first + j] += part * (z[i] - level);
            }
          }
        for (std::size_t j = 0; j < cells; ++j) h[j] = column_measure[j] > 0 ? h[j] / column_measure[j] : 0.0;
      }
    }
    return true;
  });
  if (cancelled) throw Cancelled{};
  if (!in_contact) flight(flight_start, sim.time());  // in the air at the end: as long as seen
  double z_mean = 0;
  for (const auto& [t, z] : samples) z_mean += z;
  z_mean = samples.empty() ? 0.0 : z_mean / static_cast<double>(samples.size());
  std::complex<double> c1{}, c2{}, c4{};
  for (const auto& [t, z] : samples) {
    const double dz = z - z_mean;
    c1 += dz * std::polar(1.0, -w * t);
    c2 += dz * std::polar(1.0, -0.5 * w * t);
    c4 += dz * std::polar(1.0, -0.25 * w * t);
  }
  const double scale = samples.empty() ? 0.0 : 2.0 / static_cast<double>(samples.size());
  p.com_amplitude_f_m = scale * std::abs(c1);
  p.com_amplitude_f2_m = scale * std::abs(c2);
  p.com_amplitude_f4_m = scale * std::abs(c4);
  p.airborne_fraction =
      observed_steps > 0 ? static_cast<double>(airborne_steps) / static_cast<double>(observed_steps) : 0;
  p.verdict = classify_motion(samples, frequency_hz, o.observe_periods, p.takeoff_phase_rad, p.airborne_fraction);
  p.state = p.verdict.state;
  p.evidence = p.verdict.evidence;
  const auto all_samples = static_cast<std::int64_t>(own.samples);  // the phase bins' counts together
  if (!profiles.empty() && all_samples > 0) {
    // The time average, then each phase bin's own, all cut above the highest grain seen.
    std::vector<double> mean(kMaxBins, 0.0);
    std::size_t last = 0;
    for (std::size_t b = 0; b < profiles.size(); ++b)
      for (std::size_t k = 0; k < kMaxBins; ++k) {
        mean[k] += profiles[b][k] / (static_cast<double>(all_samples) * section * profile_bin_m);
        profiles[b][k] /= static_cast<double>(std::max<std::int64_t>(1, profile_samples[b])) * section * profile_bin_m;
        if (profiles[b][k] > 0) last = std::max(last, k + 1);
      }
    mean.resize(last);
    for (auto& profile : profiles) profile.resize(last);
    p.packing_profile = mean;
    p.phase_packing_profiles = profiles;
    p.profile_bin_m = profile_bin_m;
    p.peak_packing = own.peak_packing();
    p.inverted_fraction = own.inverted_fraction();
    p.inversion_contrast = 0;
    for (const auto& phase : profiles) p.inversion_contrast = std::max(p.inversion_contrast, inversion_contrast(phase));
    const std::string v = classify_profile(own);
    if (v == "gas") p.evidence = {"peak_packing", p.peak_packing, NAN, kGasMaxPacking};
    if (v == "leidenfrost") p.evidence = {"inverted_fraction", p.inverted_fraction, NAN, kLeidenfrostMinFraction};
    if (!v.empty()) p.state = v;
  }
  if (grid) {
    p.fields = average(mean_sums, *grid);
    for (const FieldSums& ps : phase_sums) p.phase_fields.push_back(average(ps, *grid));
    p.circulation = circulation(p.fields);
    while (block_now < flow_blocks) block_starts[static_cast<std::size_t>(++block_now)] = mean_sums;
    std::vector<Circulation> block_circulations;
    const FlowLoops loops = flow_loops(p.fields);
    for (int b = 0; b < flow_blocks; ++b) {
      const FieldSums sums = difference(block_starts[static_cast<std::size_t>(b) + 1], block_starts[static_cast<std::size_t>(b)]);
      if (sums.samples > 0) block_circulations.push_back(circulation(average(sums, *grid), loops));
    }
    p.flow_noise = flow_noise(block_circulations);
    const ConvectionVerdict convection = classify_convection(p.flow_noise);
    std::erase_if(heights, [](const std::vector<double>& h) {
      return std::all_of(h.begin(), h.end(), [](double v) { return v == 0.0; });
    });
    p.undulation = undulation(heights);
    // The pattern: at the quarter of the strongest coherence, a pattern's first.
    for (std::size_t q = 0; q < hfields.size(); ++q) {
      PatternVerdict v = classify_pattern(hfields[q], hgrid.n, hgrid.cell_m);
      const bool better = p.pattern.pattern.empty() || (v.period > 0) > (p.pattern.period > 0) ||
                          ((v.period > 0) == (p.pattern.period > 0) && v.coherence > p.pattern.coherence);
      if (!v.pattern.empty() && better) {
        p.pattern = std::move(v);
        p.pattern_phase_rad = (static_cast<double>(q) - 2.0) * 0.5 * std::numbers::pi;
        p.pattern_cell_m = hgrid.cell_m;
        p.surface_m = hfields[q].back();  // the last observed period's, less its mean
        double mean = 0;
        for (double h : p.surface_m) mean += h / static_cast<double>(p.surface_m.size());
        p.surface_mean_m = mean;
        for (double& h : p.surface_m) h -= mean;
      }
    }
    // Convection before Leidenfrost, undulations after it; a gas stays a gas.
    if (p.state != "gas" && convection.rolls > 0) {
      p.state = "convection";
      p.convection_rolls = convection.rolls;
      p.evidence = {"weaker_roll_circulation_m2_s", convection.value_m2_s, convection.noise_m2_s,
                    convection.threshold_m2_s};
    } else if ((p.state == p.verdict.state) && classify_undulation(p.undulation, 2.0 * grid->width)) {
      p.state = "undulations";
      p.evidence = {"undulation_alternation", p.undulation.alternation, NAN, kUndulationMinAlternation};
    }
  }
  p.steps = sim.step_count();
}

// A point's drive parameters, before it is observed.
StatePoint point_at(double amplitude_m, double frequency_hz, double g_m_s2) {
  StatePoint p;
  p.amplitude_m = amplitude_m;
  p.frequency_hz = frequency_hz;
  p.gamma = drive_gamma(amplitude_m, frequency_hz, g_m_s2);
  return p;
}

DriveSpec sinusoid(double amplitude_m, double frequency_hz, const StatesOptions& o) {
  DriveSpec d;
  d.kind = "sinusoid";
  d.amplitude_m = amplitude_m;
  d.frequency_hz = frequency_hz;
  d.ramp_time_s = o.ramp_periods / frequency_hz;
  return d;
}

template <int D>
StatePoint bed_state_in(const BedModel& m, const SettledBed& b, double amplitude_m, double frequency_hz,
                        const StatesOptions& o) {
  StatePoint p = point_at(amplitude_m, frequency_hz, m.sim.gravity_m_s2);
  SimulationOptions so = m.sim;
  so.report_restitution = false;
  Simulation<D> sim(so, {m.bed.material});
  add_container<D>(sim, m.bed, Drive(sinusoid(amplitude_m, frequency_hz, o)));
  add_grains<D>(sim, b);
  sim.initialize();
  std::vector<std::size_t> all(b.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  const double w = m.bed.width_m;
  const double section = D == 2 ? w : m.bed.container == "cylinder" ? std::numbers::pi * w * w / 4.0 : w * w;
  // The fields' grid: nodes one mean radius apart over the box's width and 400 mean
  // diameters of height (as the profile), kernel width one mean radius.
  const double r_mean = 0.5 * (m.bed.radius_m + m.bed.radius_max_m);
  FieldGrid grid;
  grid.h = r_mean;
  grid.width = r_mean;
  grid.nx = static_cast<std::size_t>(std::floor(w / r_mean)) + 1;
  grid.nz = 801;
  grid.depth = D == 2 ? 1.0 : section / w;
  double area = 0, mass = 0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    area += solid_measure(D, b.radius[i]);
    mass += sim.state().mass[i];
  }
  p.area_per_mass = area / mass;
  p.grains = m.bed.grains;
  p.layers = layers(m.bed);
  observe<D>(sim, frequency_hz, o, p, all, 2.0 * r_mean, section, &grid);
  return p;
}

}  // namespace

StatePoint column_state(const Scenario& s, double amplitude_m, double frequency_hz, const StatesOptions& o) {
  validate(o);
  require_positive("amplitude", amplitude_m, "m");
  require_positive("frequency", frequency_hz, "Hz");
  const auto t0 = std::chrono::steady_clock::now();
  StatePoint p = point_at(amplitude_m, frequency_hz, s.model.sim.gravity_m_s2);
  ColumnSpec spec = s.model.column;
  spec.plate_drive = Drive(sinusoid(amplitude_m, frequency_hz, o));
  Simulation<2> sim(s.model.sim, {spec.material});
  build_column(sim, spec, column_equilibrium_overlaps(spec, s.model.sim.gravity_m_s2));
  sim.initialize();
  p.grains = spec.balls;
  p.layers = spec.balls;
  observe<2>(sim, frequency_hz, o, p, {0}, 0.0, 0.0);  // the bottom grain alone meets the plate
  p.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return p;
}

StatePoint bed_state(const BedModel& m, const SettledBed& b, double amplitude_m, double frequency_hz,
                     const StatesOptions& o) {
  validate(o);
  require_positive("amplitude", amplitude_m, "m");
  require_positive("frequency", frequency_hz, "Hz");
  if (b.dimension != m.bed.dimension || b.size() != static_cast<std::size_t>(m.bed.grains))
    throw ParameterError("states: the settled bed does not match the spec (dimension or grains)");
  const auto t0 = std::chrono::steady_clock::now();
  StatePoint p = m.bed.dimension == 3 ? bed_state_in<3>(m, b, amplitude_m, frequency_hz, o)
                                      : bed_state_in<2>(m, b, amplitude_m, frequency_hz, o);
  p.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return p;
}

}  // namespace shakedem
