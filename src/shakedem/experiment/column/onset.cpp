#include "shakedem/experiment/column/onset.hpp"

#include <algorithm>
#include <cmath>

#include "shakedem/experiment/search.hpp"

namespace shakedem {

Protocol protocol_from(std::string_view k) {
  if (k == "ramp") return Protocol::ramp;
  if (k == "paper") return Protocol::paper;
  if (k == "wiggle") return Protocol::wiggle;
  if (k == "chirp") return Protocol::chirp;
  keyword_fail("protocol", k, "must be one of " + protocol_keywords());
}

std::string_view keyword(Protocol p) {
  switch (p) {
    case Protocol::ramp: return "ramp";
    case Protocol::paper: return "paper";
    case Protocol::wiggle: return "wiggle";
    case Protocol::chirp: return "chirp";
  }
  return "ramp";
}

void require_ramp_seconds(const OnsetOptions& opt, double f_hz, std::string_view f_key) {
  if (!(opt.ramp_time_s * f_hz >= kMinRampPeriods))
    parameter_fail("onset.ramp_time_s", opt.ramp_time_s, "s",
                   fmt::format("at {} = {:g} Hz is {:.3g} drive periods; must be >= {:g} periods, {:g} s ({}), or 0 "
                               "for ramp_periods",
                               f_key, f_hz, opt.ramp_time_s * f_hz, kMinRampPeriods, kMinRampPeriods / f_hz,
                               kMinRampReason));
}

void OnsetOptions::validate() const {
  // Named by their scenario keys ([onset]); the command line renames the ones given as options.
  require_positive("onset.fmin_hz", fmin_hz, "Hz");
  require_positive("onset.fmax_hz", fmax_hz, "Hz");
  if (!(fmin_hz < fmax_hz))
    throw ParameterError(
        fmt::format("onset.fmin_hz = {:g} Hz, onset.fmax_hz = {:g} Hz: fmin must be < fmax", fmin_hz, fmax_hz));
  require_positive("onset.tolerance_hz", tolerance_hz, "Hz");
  require_bounded_bisection(fmin_hz, fmax_hz, tolerance_hz, "onset.tolerance_hz");
  require_ramp_periods("onset.ramp_periods", ramp_periods);
  require_non_negative("onset.hold_periods", hold_periods, "periods");
  require_positive("onset.abrupt_periods", abrupt_periods, "periods");
  require_open_range("onset.chirp_start_gamma", chirp_start_gamma, "", 0.0, 1.0);
  require_non_negative("onset.ramp_time_s", ramp_time_s, "s");
  require_non_negative("onset.duration_s", duration_s, "s");
  require_positive("onset.scan_step_hz", scan_step_hz, "Hz");
  if (protocol == Protocol::paper || protocol == Protocol::wiggle)
    require_bounded_scan(fmin_hz, fmax_hz, scan_step_hz, "onset.scan_step_hz");
  require_positive("onset.chirp_rate_hz_s", chirp_rate_hz_s, "Hz/s");
  if (duration_s > 0.0 && ramp_time_s > 0.0 && protocol == Protocol::ramp && !(duration_s > ramp_time_s))
    throw ParameterError(
        fmt::format("onset.duration_s = {:g} s: must be > onset.ramp_time_s = {:g} s (the ramp is included)",
                    duration_s, ramp_time_s));
}

void check_search_duration(const OnsetOptions& opt) {
  // The search's lowest frequency has the longest quarter period.
  if (opt.ramp_time_s > 0.0 && opt.protocol == Protocol::ramp) require_ramp_seconds(opt, opt.fmin_hz, "onset.fmin_hz");
  // A ramp run that ends before the full amplitude is on would report where a
  // partial amplitude reaches the threshold. The ramp is ramp_periods / f long,
  // longest at fmin.
  if (opt.duration_s > 0.0 && opt.ramp_time_s == 0.0 && opt.protocol == Protocol::ramp &&
      !(opt.duration_s > opt.ramp_periods / opt.fmin_hz))
    throw ParameterError(fmt::format("onset.duration_s = {:g} s: must be longer than the ramp of {:g} periods at fmin = {:g} "
                                     "Hz ({:g} s), or the amplitude is never fully on",
                                     opt.duration_s, opt.ramp_periods, opt.fmin_hz, opt.ramp_periods / opt.fmin_hz));
}

ProtocolRun protocol_run(const OnsetOptions& opt, double amplitude, double f) {
  DriveSpec d;
  d.amplitude_m = amplitude;
  d.frequency_hz = f;
  const double period = 1.0 / f;
  switch (opt.protocol) {
    case Protocol::ramp: {
      d.kind = "sinusoid";
      d.ramp_time_s = opt.ramp_time_s > 0.0 ? opt.ramp_time_s : opt.ramp_periods * period;
      const double len = opt.duration_s > 0.0 ? opt.duration_s : d.ramp_time_s + opt.hold_periods * period;
      return {Drive(d), len};
    }
    case Protocol::paper:
    case Protocol::wiggle: {
      d.kind = opt.protocol == Protocol::paper ? "sinusoid" : "wiggle";
      const double len = opt.duration_s > 0.0 ? opt.duration_s : opt.abrupt_periods * period;
      return {Drive(d), len};
    }
    case Protocol::chirp: {
      d.kind = "chirp";
      d.chirp_rate_hz_s = opt.chirp_rate_hz_s;
      d.ramp_time_s = opt.ramp_time_s > 0.0 ? opt.ramp_time_s : opt.ramp_periods * period;
      const double len = opt.duration_s > 0.0 ? opt.duration_s : (opt.fmax_hz - f) / opt.chirp_rate_hz_s;
      return {Drive(d), len};
    }
  }
  return {Drive(d), 0.0};
}

namespace {

void check_dimension(const ColumnModel& model) {
  if (model.dimension != 2 && model.dimension != 3)
    parameter_fail("dimension", model.dimension, "", "must be 2 (discs in a plane) or 3 (spheres)");
}

template <int D>
StartupReport check_column_in(const ColumnModel& model) {
  Simulation<D> sim(model.sim, {model.column.material});
  build_column(sim, model.column, column_equilibrium_overlaps(model.column, model.sim.gravity_m_s2));
  return sim.initialize();
}

// The same run in 2D or 3D: the column stands on the last axis in both.
template <int D>
Separation observe_run_in(const ColumnModel& model, const Drive& drive, double duration_s, const OnsetOptions& opt) {
  ColumnSpec spec = model.column;
  spec.plate_drive = drive;
  SimulationOptions so = model.sim;
  so.report_restitution = false;  // the theory's collision is only for reports
  Simulation<D> sim(so, {spec.material});
  build_column(sim, spec, column_equilibrium_overlaps(spec, model.sim.gravity_m_s2));
  sim.initialize();

  // The analytic equilibrium must really be at rest: every net force tiny
  // next to the grain's weight (the drive starts with zero plate velocity).
  const auto& st = sim.state();
  const std::size_t n = st.n;
  for (std::size_t i = 0; i < n; ++i) {
    const double f = norm(st.force_on(i));
    if (!(f <= 1e-6 * st.mass[i] * model.sim.gravity_m_s2))
      throw SimulationError(fmt::format("the column did not start at rest: grain {} feels a net force {:.3g} N", i, f));
  }

  Separation sep;
  const bool single = n == 1;
  const std::size_t top = n - 1;
  auto top_overlap = [&](const Simulation<D>& s) { return single ? s.wall_overlap(0, 0) : s.overlap(top - 1, top); };
  const PairCoefficients top_pc = single ? sim.wall_coefficients(0, 0) : sim.pair_coefficients(top - 1, top);
  auto top_force = [&](const Simulation<D>& s) {
    return single ? s.wall_normal_force(0, 0) : s.normal_force(top - 1, top, top_pc);
  };
  const auto steps = sim.steps_for(duration_s);
  sep.top_weight_n = st.mass[top] * model.sim.gravity_m_s2;
  double fmin = INFINITY;
  sim.run(steps, [&](const Simulation<D>& s) {
    const double t = s.time();
    const double ftop = top_force(s);
    fmin = std::min(fmin, ftop);
    if (std::isnan(sep.force_zero_time_s) && ftop <= 0.0) sep.force_zero_time_s = t;
    if (opt.watch_all_contacts && sep.first_open_contact < 0) {
      if (s.wall_overlap(0, 0) < 0.0) sep.first_open_contact = 0;
      for (std::size_t k = 1; k < n && sep.first_open_contact < 0; ++k)
        if (s.overlap(k - 1, k) < 0.0) sep.first_open_contact = static_cast<int>(k);
      if (sep.first_open_contact >= 0) sep.first_open_time_s = t;
    }
    if (top_overlap(s) < 0.0) {
      sep.detached = true;
      sep.time_s = t;
      sep.frequency_hz = drive.frequency_hz(t);
      sep.phase_rad = std::fmod(drive.phase(t), 2.0 * std::numbers::pi);
      sep.plate_acceleration_m_s2 = drive.at(t).acceleration_m_s2;
      return false;
    }
    if ((s.step_count() & 4095) == 0 && opt.cancel && opt.cancel->load(std::memory_order_relaxed)) throw Cancelled{};
    return true;
  });
  sep.steps = sim.step_count();
  sep.top_force_min_n = fmin;
  return sep;
}

}  // namespace

StartupReport check_column(const ColumnModel& model) {
  check_dimension(model);
  return model.dimension == 3 ? check_column_in<3>(model) : check_column_in<2>(model);
}

Separation observe_run(const ColumnModel& model, const Drive& drive, double duration_s, const OnsetOptions& opt) {
  check_dimension(model);
  return model.dimension == 3 ? observe_run_in<3>(model, drive, duration_s, opt)
                              : observe_run_in<2>(model, drive, duration_s, opt);
}

namespace {

struct Search {
  const ColumnModel& model;
  double amplitude;
  const OnsetOptions& opt;
  OnsetResult& res;

  Separation at(double f) {
    const ProtocolRun run = protocol_run(opt, amplitude, f);
    Separation s = observe_run(model, run.drive, run.duration_s, opt);
    ++res.runs;
    res.steps += s.steps;
    return s;
  }

  auto run_at() {
    return [this](double f) { return at(f); };
  }
  static bool detached(const Separation& s) { return s.detached; }
  void found(const SearchResult<Separation>& r) {
    res.detached = true;
    res.critical_frequency_hz = r.hi;
    res.bracket_low_hz = r.lo;
    res.at_onset = *r.at_hi;
  }
  // lo does not separate, hi does (sep_hi its run): halve to the tolerance.
  void bisect(double lo, double hi, Separation sep_hi) {
    found(shakedem::bisect(lo, hi, sep_hi, opt.tolerance_hz, run_at(), detached));
  }

  // The onset of a slowly ramped drive lies near the quasi-static
  // f_qs = sqrt(g/A)/(2 pi). A first run just above it must separate, one
  // below it must not (else widen geometrically). The run below also tells
  // how close it came: quasi-statically the top contact's smallest force is
  // m g (1 - Gamma/Gamma_c), which estimates Gamma_c; a narrow bracket around
  // that estimate is probed (and widened if wrong) and then bisected. The
  // answer is always a bracket [lo, hi] of width <= tolerance with a run at lo
  // that did not separate and one at hi that did.
  void ramp() {
    const double fqs = quasi_static_frequency(model.sim.gravity_m_s2, amplitude);
    double hi = std::clamp(1.005 * fqs, opt.fmin_hz, opt.fmax_hz);
    Separation s_hi = at(hi);
    while (!s_hi.detached) {
      if (hi >= opt.fmax_hz) return out_of_range_high();
      hi = std::min(opt.fmax_hz, hi * 1.05);
      s_hi = at(hi);
    }
    double lo = std::clamp(0.97 * fqs, opt.fmin_hz, hi);
    Separation s_lo;
    for (;;) {
      if (lo >= hi) lo = std::max(opt.fmin_hz, hi * 0.95);
      s_lo = at(lo);
      if (!s_lo.detached) break;
      hi = lo, s_hi = s_lo;
      if (lo <= opt.fmin_hz) return out_of_range_low();
      lo = std::max(opt.fmin_hz, lo * 0.95);
    }
    // Estimate from the run at lo, then probe lo' = f_est - w and hi' = f_est + w.
    const double margin = 1.0 - s_lo.top_force_min_n / s_lo.top_weight_n;  // ~ Gamma(lo) / Gamma_c
    if (margin > 0.0 && margin < 1.0) {
      const double f_est = lo / std::sqrt(margin);
      double w = opt.tolerance_hz;
      while (hi - lo > 2.0 * w && f_est > lo && f_est < hi) {
        const double a = std::max(lo, f_est - w), b = std::min(hi, f_est + w);
        if (b < hi) {
          Separation s = at(b);
          if (s.detached) hi = b, s_hi = s;
          else lo = b;
        }
        if (a > lo && a < hi) {
          Separation s = at(a);
          if (s.detached) hi = a, s_hi = s;
          else lo = a;
        }
        if (hi - lo <= 2.0 * w + 1e-12) break;
        w *= 4.0;  // the estimate missed: look wider around it
      }
    }
    bisect(lo, hi, s_hi);
  }

  // Abrupt starts: scan upward from fmin, refine the first step that separates
  // (experiment/search.hpp, the search the bed shares).
  void scan() {
    const auto r =
        scan_then_bisect({opt.fmin_hz, opt.fmax_hz, opt.scan_step_hz, opt.tolerance_hz}, run_at(), detached);
    switch (r.outcome) {
      case ScanOutcome::found: return found(r);
      case ScanOutcome::at_minimum: return out_of_range_low();
      case ScanOutcome::above_range: return out_of_range_high();
    }
  }

  // One slow sweep of the frequency, started where Gamma = chirp_start_gamma (or lower if
  // it separates too early to be a slow-sweep answer).
  void chirp() {
    const double fqs = quasi_static_frequency(model.sim.gravity_m_s2, amplitude);
    double f0 = std::clamp(std::sqrt(opt.chirp_start_gamma) * fqs, opt.fmin_hz, opt.fmax_hz);
    for (;;) {
      const ProtocolRun run = protocol_run(opt, amplitude, f0);
      Separation s = observe_run(model, run.drive, run.duration_s, opt);
      ++res.runs;
      res.steps += s.steps;
      const double settle = run.drive.ramp_time_s() + 2.0 / f0;  // ramp plus two periods
      if (s.detached && s.time_s < settle) {
        if (f0 <= opt.fmin_hz) return out_of_range_low();
        f0 = std::max(opt.fmin_hz, 0.9 * f0);
        continue;
      }
      if (!s.detached) {
        chirp_end_hz_ = run.drive.frequency_hz(run.duration_s);
        return out_of_range_high();
      }
      res.detached = true;
      res.critical_frequency_hz = s.frequency_hz;
      res.bracket_low_hz = s.frequency_hz - opt.chirp_rate_hz_s / s.frequency_hz;  // one period earlier
      res.at_onset = s;
      return;
    }
  }

  void out_of_range_high() {
    if (opt.protocol == Protocol::chirp && opt.duration_s > 0.0)
      res.note += fmt::format("no separation in the chirp's {:g} s (it ended at {:g} Hz, below fmax = {:g} Hz). ",
                              opt.duration_s, chirp_end_hz_, opt.fmax_hz);
    else
      res.note += fmt::format("no separation up to fmax = {:g} Hz. ", opt.fmax_hz);
  }
  double chirp_end_hz_ = kNaN;
  void out_of_range_low() {
    res.note += fmt::format("already separates at fmin = {:g} Hz: the onset lies below the range. ", opt.fmin_hz);
  }
};

}  // namespace

OnsetResult find_onset(const ColumnModel& model, double amplitude_m, const OnsetOptions& opt) {
  opt.validate();
  check_search_duration(opt);
  validate(model.column);
  require_positive("amplitude_m", amplitude_m, "m");
  OnsetResult res;
  res.balls = model.column.balls;
  res.amplitude_m = amplitude_m;
  res.protocol = opt.protocol;
  Search search{model, amplitude_m, opt, res};
  switch (opt.protocol) {
    case Protocol::ramp: search.ramp(); break;
    case Protocol::paper:
    case Protocol::wiggle: search.scan(); break;
    case Protocol::chirp: search.chirp(); break;
  }
  if (opt.protocol == Protocol::paper || opt.protocol == Protocol::wiggle)
    res.note += "abrupt start: the plate's acceleration jumps at t = 0 and kicks the column, so it separates "
                "earlier than under a slow ramp. ";
  if (res.detached) {
    const double w = 2.0 * std::numbers::pi * res.critical_frequency_hz;
    res.critical_acceleration_m_s2 = amplitude_m * w * w;
    res.gamma = res.critical_acceleration_m_s2 / model.sim.gravity_m_s2;
  }
  if (!res.note.empty() && res.note.back() == ' ') res.note.pop_back();
  return res;
}

}  // namespace shakedem
