#include "shakedem/experiment/bed/bed.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <numbers>
#include <numeric>
#include <random>
#include <sstream>

#include "shakedem/base/atomic_file.hpp"
#include "shakedem/engine/neighbor/spatial_order.hpp"
#include "shakedem/experiment/bed/box.hpp"
#include "shakedem/experiment/bed/rigid_bed.hpp"
#include "shakedem/experiment/search.hpp"
#include "shakedem/geometry/drive.hpp"

namespace shakedem {

namespace {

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
  if (b.grains < 1 || b.grains > kMaxBedGrains)
    parameter_fail("bed.grains", b.grains, "",
                   fmt::format("must be an integer in [1, {}] (a bound on memory: ~0.4 kB per grain)", kMaxBedGrains));
  require_positive("bed.radius_m", b.radius_m, "m");
  if (!(b.radius_m >= kMinGrainRadiusM))
    parameter_fail("bed.radius_m", b.radius_m, "m",
                   fmt::format("must be >= {:g} m (a nanometre: below it no continuum contact holds)", kMinGrainRadiusM));
  require_positive("bed.radius_max_m", b.radius_max_m, "m");
  if (b.radius_max_m < b.radius_m)
    parameter_fail(
        "bed.radius_max_m", b.radius_max_m, "m",
        fmt::format("must be >= bed.radius_m = {:g} m (radii uniform in [radius_m, radius_max_m])", b.radius_m));
  require_positive("bed.width_m", b.width_m, "m");
  if (!(b.width_m > 2.0 * b.radius_max_m))
    parameter_fail("bed.width_m", b.width_m, "m",
                   fmt::format("must be > one grain diameter 2 bed.radius_max_m = {:g} m", 2.0 * b.radius_max_m));
  if (b.container != "box" && b.container != "cylinder")
    keyword_fail("bed.container", b.container, "must be one of box, cylinder");
  if (b.container == "cylinder" && b.dimension != 3)
    keyword_fail("bed.container", b.container, "a cylinder needs dimension = 3 (a 2D bed lies in a box)");
  b.material.validate("bed.material");
  require_open_range("bed.fill_fraction", b.fill_fraction, "", 0.0, 0.5);
  if (!(b.fill_fraction >= kMinFillFraction))
    parameter_fail("bed.fill_fraction", b.fill_fraction, "",
                   fmt::format("must be in [{:g}, 0.5) (the fill's height is the bed's / fill_fraction)",
                               kMinFillFraction));
  require_positive("bed.settle_energy_fraction", b.settle_energy_fraction, "");
  require_positive("bed.settle_check_s", b.settle_check_s, "s");
  require_positive("bed.settle_max_time_s", b.settle_max_time_s, "s");
  require_non_negative("bed.pour_drag_per_s", b.pour_drag_per_s, "1/s");
  require_non_negative("bed.relax_drag_per_s", b.relax_drag_per_s, "1/s");
  require_non_negative("bed.check_time_s", b.check_time_s, "s");
  // Each settling phase stops at settle_max_time_s: a longer check or check interval can never end at rest.
  if (!(b.check_time_s <= b.settle_max_time_s))
    parameter_fail("bed.check_time_s", b.check_time_s, "s",
                   fmt::format("must be <= bed.settle_max_time_s = {:g} s (the check is a settling phase)",
                               b.settle_max_time_s));
  if (!(b.settle_check_s <= b.settle_max_time_s))
    parameter_fail("bed.settle_check_s", b.settle_check_s, "s",
                   fmt::format("must be <= bed.settle_max_time_s = {:g} s", b.settle_max_time_s));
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

double layers(const BedSpec& b) {
  const double d = b.radius_m + b.radius_max_m, w = b.width_m;
  const double section = b.dimension == 2 ? w : b.container == "cylinder" ? std::numbers::pi * w * w / 4 : w * w;
  const double f = static_cast<double>(b.grains) * (b.dimension == 2 ? d : d * d) / section;
  return std::round(f * 1e9) / 1e9;  // 6, not 5.999999999999999 (a label)
}

bool inside_container(const BedSpec& b, double x, double y, double margin) {
  const double w = b.width_m;
  if (b.container == "cylinder") {
    const double hx = x - 0.5 * w, hy = y - 0.5 * w, r = 0.5 * w - margin;
    return r > 0.0 && hx * hx + hy * hy <= r * r;
  }
  const bool in_x = x >= margin && x <= w - margin;
  return b.dimension == 2 ? in_x : in_x && y >= margin && y <= w - margin;
}

double packing_fraction(const SettledBed& s, const BedSpec& b) {
  const double width_m = b.width_m;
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
  // The points each grain covers, looked for in its bounding box only (O(n)
  // for the grains, not O(points x n)); a point's coordinates are computed
  // as the count below reads them, so the covered set is exactly that of
  // testing every point against every grain.
  const auto point = [&](std::int64_t ix, std::int64_t iy, std::int64_t iz, double* p) {
    p[0] = lo + (static_cast<double>(ix) + 0.5) * h;
    p[1] = lo + (static_cast<double>(iy) + 0.5) * h;
    p[2] = 0;
    p[dim - 1] = lo + (static_cast<double>(iz) + 0.5) * h;
  };
  const std::int64_t counts[3] = {nx, dim == 3 ? ny : nz, dim == 3 ? nz : 1};
  std::vector<std::uint8_t> covered(static_cast<std::size_t>(nx * ny * nz), 0);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = s.radius[i];
    std::int64_t first[3] = {0, 0, 0}, last[3] = {0, 0, 0};
    for (int a = 0; a < dim; ++a) {
      const double x = s.pos[static_cast<std::size_t>(a) * n + i];
      // Points whose centre lies within [x - r, x + r] along a, one more on each side.
      first[a] = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::floor((x - r - lo) / h - 0.5)) - 1);
      last[a] = std::min<std::int64_t>(counts[a] - 1, static_cast<std::int64_t>(std::ceil((x + r - lo) / h - 0.5)) + 1);
    }
    for (std::int64_t u = first[0]; u <= last[0]; ++u)
      for (std::int64_t v = first[1]; v <= last[1]; ++v)
        for (std::int64_t w = first[2]; w <= last[2]; ++w) {
          const std::int64_t ix = u, iy = dim == 3 ? v : 0, iz = dim == 3 ? w : v;
          double p[3];
          point(ix, iy, iz, p);
          double d2 = 0;
          for (int a = 0; a < dim; ++a) {
            const double dx = p[a] - s.pos[static_cast<std::size_t>(a) * n + i];
            d2 += dx * dx;
          }
          if (d2 < r * r) covered[static_cast<std::size_t>((ix * ny + iy) * nz + iz)] = 1;
        }
  }
  std::int64_t inside = 0, total = 0;
  for (std::int64_t ix = 0; ix < nx; ++ix)
    for (std::int64_t iy = 0; iy < ny; ++iy)
      for (std::int64_t iz = 0; iz < nz; ++iz) {
        double p[3];
        point(ix, iy, iz, p);
        if (b.container == "cylinder" && !inside_container(b, p[0], p[1], lo)) continue;  // the disc, not its square
        ++total;
        inside += covered[static_cast<std::size_t>((ix * ny + iy) * nz + iz)];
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
bool top_layer_airborne(const Simulation<D>& sim, const std::vector<std::size_t>& top,
                        const std::vector<char>& in_top) {
  const State<D>& s = sim.state();
  const double* z = s.pos.data() + static_cast<std::size_t>(D - 1) * s.n;
  for (std::size_t i : top)
    for (std::size_t w = 0; w < sim.walls().size(); ++w) {
      const Plane<D>* floor = sim.walls()[w].plane();  // a plane facing up
      if (floor && floor->normal[D - 1] > 0.0 && sim.wall_overlap(i, w) > 0.0) return false;
    }
  // Top grain a rests on grain b below it, outside the top layer (over the
  // pairs that can touch: O(pairs), not O(top n)).
  const auto rests_on = [&](std::size_t a, std::size_t b) {
    return in_top[a] && !in_top[b] && z[b] < z[a] && sim.overlap(a, b) > 0.0;
  };
  bool supported = false;
  sim.for_each_pair_in_reach([&](std::size_t i, std::size_t j) {
    if (!supported && (rests_on(i, j) || rests_on(j, i))) supported = true;
  });
  return !supported;
}

template double centre_of_mass_height<2>(const Simulation<2>&);
template double centre_of_mass_height<3>(const Simulation<3>&);
template double granular_temperature<2>(const Simulation<2>&);
template double granular_temperature<3>(const Simulation<3>&);
template bool top_layer_airborne<2>(const Simulation<2>&, const std::vector<std::size_t>&, const std::vector<char>&);
template bool top_layer_airborne<3>(const Simulation<3>&, const std::vector<std::size_t>&, const std::vector<char>&);

// --- driven run ----------------------------------------------------------------

namespace {

// A period as kPeriodValues doubles (the integers are exact), for checkpoints.
constexpr std::size_t kPeriodValues = 10;
void append_period(std::vector<double>& out, const BedPeriod& p) {
  out.insert(out.end(), {static_cast<double>(p.period), p.t_start_s, p.t_end_s, p.envelope, p.com_height_m,
                         p.expansion_m, p.temperature_m2_s2, p.airborne_fraction, p.contacts,
                         static_cast<double>(p.samples)});
}
BedPeriod period_from(const double* v) {
  return {static_cast<int>(v[0]), v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], static_cast<int>(v[9])};
}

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
  add_container<D>(sim, m.bed, drive);
  add_grains<D>(sim, settled);
  BedRunResult res;
  Checkpointer checkpoints(opt.checkpoints, m.sim.dt_s);
  const CheckpointReader* from = checkpoints.resume();
  res.report = from ? sim.resume(*from) : sim.initialize();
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
  // The checkpoint's records of the periods: closed ones, and the one in progress.
  auto save = [&](CheckpointWriter& w) {
    std::vector<double> closed;
    for (const BedPeriod& p : res.periods) append_period(closed, p);
    w.put("bed.periods", closed);
    std::vector<double> open;
    append_period(open, cur);
    w.put("bed.period_in_progress", open);
    w.put("bed.sums", std::vector<double>{sum_z, sum_t, sum_c, static_cast<double>(airborne)});
    if (opt.snapshots) opt.snapshots->save(w, "bed.snapshots");
    if (opt.movie) opt.movie->save(w, "bed.movie");
  };
  start_period(0);
  if (from) {
    res.periods = bed_periods_saved(*from);
    cur = period_from(from->f64s("bed.period_in_progress", kPeriodValues).data());
    const std::vector<double> sums = from->f64s("bed.sums", 4);
    sum_z = sums[0];
    sum_t = sums[1];
    sum_c = sums[2];
    airborne = static_cast<int>(sums[3]);
    res.resumed_at_step = sim.step_count();
    checkpoints.resumed_at(sim.step_count());
  } else if (frame_stride > 0 && opt.frame_sink) {
    opt.frame_sink(capture_frame(sim));
  }
  const std::int64_t steps = sim.steps_until(duration_s, "--duration");
  // The pictures at the steps nearest their phases, their storage reserved now.
  BedPictures* const pictures[] = {opt.snapshots, opt.movie};
  const char* const picture_records[] = {"bed.snapshots", "bed.movie"};
  auto picture = [&](const Simulation<D>& s, BedPictures& p) {
    p.record(s, s.wall_level(0, s.time()), drive.phase(s.time()));  // wall 0: the floor
  };
  for (int k = 0; k < 2; ++k) {
    if (!pictures[k]) continue;
    pictures[k]->prepare(settled.size(), dt, sim.step_count(), !from);
    if (from) pictures[k]->restore(*from, picture_records[k]);
    if (!from && pictures[k]->next_step() == 0) picture(sim, *pictures[k]);
  }
  // Observed only at the steps that sample or write a frame (run_every).
  const std::int64_t every = frame_stride > 0 && opt.frame_sink ? std::gcd(stride, frame_stride) : stride;
  auto observe = [&](const Simulation<D>& s) {
    const std::int64_t k = s.step_count();
    if (frame_stride > 0 && opt.frame_sink && k % frame_stride == 0) opt.frame_sink(capture_frame(s));
    for (BedPictures* p : pictures)
      if (p && k == p->next_step()) picture(s, *p);
    if (k % stride == 0) {
      const double t = s.time();
      const int p = static_cast<int>(std::floor(t / period));
      if (p != cur.period) {
        close_period();
        res.interrupted = opt.cancel && opt.cancel->load(std::memory_order_relaxed);
        start_period(p);
      }
      sum_z += centre_of_mass_height(s);
      sum_t += granular_temperature(s);
      sum_c += static_cast<double>(s.contact_count());
      airborne += top_layer_airborne(s, top, in_top) ? 1 : 0;
      ++cur.samples;
      if (opt.on_sample) opt.on_sample(t);
    }
    if (res.interrupted || checkpoints.due(k)) checkpoints.write(s, save);
    return !res.interrupted;
  };
  // In segments that end at the pictures' steps (observed there; the same bits as one run).
  for (std::int64_t left = steps; left > 0 && !res.interrupted;) {
    std::int64_t n = left;
    for (BedPictures* p : pictures)
      if (p && p->next_step() > sim.step_count()) n = std::min(n, p->next_step() - sim.step_count());
    const std::int64_t done = sim.run_every(n, every, observe);
    left -= done;
    if (done < n) break;
  }
  // A checkpoint at the end holds the period in progress as the observer left it.
  if (checkpoints.scheduled() && checkpoints.last_step() != sim.step_count()) checkpoints.write(sim, save);
  res.checkpoints = checkpoints.written();
  // The last period counts only if the run covered it (the sample at its end belongs to the next).
  if (!res.interrupted && sim.time() >= cur.t_end_s - 0.5 * dt) close_period();
  res.steps = sim.step_count();
  return res;
}

}  // namespace

std::vector<BedPeriod> bed_periods_saved(const CheckpointReader& r) {
  const std::vector<double> v = r.f64s("bed.periods");
  if (v.size() % kPeriodValues != 0) r.fail("record bed.periods is not a whole number of periods");
  std::vector<BedPeriod> out;
  for (std::size_t k = 0; k < v.size(); k += kPeriodValues) out.push_back(period_from(v.data() + k));
  return out;
}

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
  TempFile f = output_temp_file(csv_path, "--out");
  std::fputs(kBedCsvHeader, f.get());
  std::fputc('\n', f.get());
  auto user = opt.on_period;
  std::string line;
  if (opt.checkpoints.resume)
    for (const BedPeriod& p : bed_periods_saved(*opt.checkpoints.resume)) {
      line = bed_csv_row(p);
      line += '\n';
      std::fputs(line.c_str(), f.get());
    }
  opt.on_period = [&](const BedPeriod& p) {
    line = bed_csv_row(p);
    line += '\n';
    std::fputs(line.c_str(), f.get());
    std::fflush(f.get());
    if (user) user(p);
  };
  BedRunResult r = run_bed(m, settled, drive, duration_s, opt);
  f.commit();
  return r;
}

// --- onset -----------------------------------------------------------------------

void BedOnsetOptions::validate() const {
  // Named by their scenario keys ([bed_onset]); the command line renames the ones given as options.
  require_positive("bed_onset.fmin_hz", fmin_hz, "Hz");
  require_positive("bed_onset.fmax_hz", fmax_hz, "Hz");
  if (!(fmin_hz < fmax_hz))
    throw ParameterError(fmt::format("bed_onset.fmin_hz = {:g} Hz, bed_onset.fmax_hz = {:g} Hz: fmin must be < fmax",
                                     fmin_hz, fmax_hz));
  require_positive("bed_onset.scan_step_hz", scan_step_hz, "Hz");
  require_bounded_scan(fmin_hz, fmax_hz, scan_step_hz, "bed_onset.scan_step_hz");
  require_positive("bed_onset.tolerance_hz", tolerance_hz, "Hz");
  require_bounded_bisection(fmin_hz, fmax_hz, tolerance_hz, "bed_onset.tolerance_hz");
  require_ramp_periods("bed_onset.ramp_periods", ramp_periods);
  require_positive("bed_onset.observe_periods", observe_periods, "periods");
  if (!(ramp_periods + observe_periods <= kMaxBedPeriods))
    parameter_fail(ramp_periods > observe_periods ? "bed_onset.ramp_periods" : "bed_onset.observe_periods",
                   std::max(ramp_periods, observe_periods), "periods",
                   fmt::format("the envelope and the observation together must be at most {:g} periods",
                               kMaxBedPeriods));
  if (!(airborne_threshold >= 0.0 && airborne_threshold < 1.0))
    parameter_fail("bed_onset.airborne_threshold", airborne_threshold, "", "must be in [0, 1)");
  if (samples_per_period < 1)
    parameter_fail("bed_onset.samples_per_period", samples_per_period, "", "must be an integer >= 1");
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
    if (opt.on_run) opt.on_run(r);
    return r;
  };
  const auto r = scan_then_bisect({opt.fmin_hz, opt.fmax_hz, opt.scan_step_hz, opt.tolerance_hz}, at,
                                  [](const BedOnsetRun& run) { return run.fluidized; });
  switch (r.outcome) {
    case ScanOutcome::above_range:
      res.note = fmt::format("the top layer never became airborne up to fmax = {:g} Hz", opt.fmax_hz);
      return res;
    case ScanOutcome::at_minimum:
      res.found = true;
      res.critical_frequency_hz = r.hi;
      res.note = fmt::format("already fluidized at fmin = {:g} Hz: the onset is at or below it", opt.fmin_hz);
      break;
    case ScanOutcome::found:
      res.found = true;
      res.critical_frequency_hz = r.hi;
      res.bracket_low_hz = r.lo;
      break;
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
                       drive_gamma(r.amplitude_m, run.frequency_hz, g_m_s2), run.fluidized ? 1 : 0,
                       run.max_airborne_fraction, run.max_expansion_m, run.max_temperature_m2_s2, run.steps);
  return out;
}

std::string rigid_bed_csv(double gamma_lo, double gamma_hi, int points) {
  if (!(gamma_lo >= 0.0 && gamma_hi <= 3.0 && gamma_lo < gamma_hi && points >= 2))
    throw std::invalid_argument(
        fmt::format("rigid_bed_csv: Gamma {:g} to {:g} in {} points (allowed: 0 <= lo < hi <= 3, "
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
