// Pictures of a driven bed: every grain's position, radius and speed at
// fixed phases of every drive period (P per period), kept for the last few
// periods in a ring reserved before the run (prepare), so that the step loop
// allocates nothing and a resumed run, whatever its new duration, has them.
// At the end the table takes the last whole periods: bed_snapshots.csv the
// last one (P phases), bed_movie.csv the last three (20 frames each).
// SI units; 2D beds have z = 0 (y is up), 3D beds z up.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "shakedem/base/checkpoint.hpp"
#include "shakedem/engine/simulation.hpp"

namespace shakedem {

// The snapshots of one drive period: phases 0, 1/P, ..., (P-1)/P of it.
inline constexpr int kSnapshotPhases2D = 6;
inline constexpr int kSnapshotPhases3D = 4;
// --movie: frames per drive period, and how many periods at most (the last whole ones).
inline constexpr int kMovieFramesPerPeriod = 20;
inline constexpr int kMovieMaxPeriods = 3;
// The largest movie: frames x grains (gnuplot draws every grain of every frame).
inline constexpr std::int64_t kMaxMovieGrainFrames = 100000;

// The whole drive periods of a run of duration_s [s] (one short by 1 ppm counts).
inline int whole_periods(double duration_s, double period_s) {
  return static_cast<int>(std::floor(duration_s / period_s + 1e-6));
}

class BedPictures {
 public:
  BedPictures() = default;
  // `per_period` instants in each period of length period_s [s]; the last
  // `kept` periods are held.
  BedPictures(int per_period, int kept, double period_s) : per_(per_period), kept_(kept), period_s_(period_s) {}
  // The snapshots' ring (the last whole period and the one in progress) and the movie's.
  static BedPictures snapshots(int dimension, double period_s) {
    return {dimension == 3 ? kSnapshotPhases3D : kSnapshotPhases2D, 2, period_s};
  }
  static BedPictures movie(double period_s) { return {kMovieFramesPerPeriod, kMovieMaxPeriods + 1, period_s}; }
  // The frames of the table of a run of duration_s: the last min(periods, whole) whole periods' instants
  // (a run shorter than a period: one period's).
  std::size_t frames(double duration_s, int periods) const;

  // Before the run: the storage for n grains, the time step, the first
  // instant after `step` (the run's start: at it).
  void prepare(std::size_t n, double dt_s, std::int64_t step, bool at_step);
  // The step of the next instant.
  std::int64_t next_step() const { return step_of(period_, phase_); }
  // At next_step(): copies the grains into the ring.
  template <int D>
  void record(const Simulation<D>& sim, double plate_m, double phase_rad) {
    const State<D>& s = sim.state();
    const std::size_t n = s.n;
    while (next_step() == sim.step_count()) {
      const std::size_t slot = static_cast<std::size_t>((period_ % kept_) * per_ + phase_);
      double* out = values_.data() + slot * n * kValues;
      for (std::size_t i = 0; i < n; ++i, out += kValues) {
        double v2 = 0;
        for (int d = 0; d < D; ++d) {
          out[d] = s.pos[static_cast<std::size_t>(d) * n + i];
          v2 += s.vel[static_cast<std::size_t>(d) * n + i] * s.vel[static_cast<std::size_t>(d) * n + i];
        }
        if constexpr (D == 2) out[2] = 0.0;
        out[3] = s.radius[i];
        out[4] = std::sqrt(v2);
      }
      const double deg = std::fmod(phase_rad * 180.0 / std::numbers::pi, 360.0);
      info_[slot] = {static_cast<double>(period_), sim.time(), plate_m,
                     deg > 360.0 - 1e-6 ? 0.0 : deg};  // a whole period less round-off: 0
      if (++phase_ == per_) phase_ = 0, ++period_;
    }
  }

  // Checkpoint records NAME.info and NAME.values: the ring as it is.
  void save(CheckpointWriter& w, const std::string& name) const;
  void restore(const CheckpointReader& r, const std::string& name);

  // The table of the last min(periods, whole) whole periods of a run of
  // duration_s: `index` (phase or frame, from 0), time_s, phase_deg (w t mod
  // 360), plate_m (the floor's level), grain, x_m, y_m, z_m, r_m, speed_m_s;
  // one row per grain per instant; `by_height`: each instant's rows in order
  // of height (a top view drawn in that order shows the highest grains).
  // Empty if an instant is missing.
  std::string csv(const std::string& index, double duration_s, int periods, bool by_height) const;

 private:
  std::int64_t step_of(std::int64_t period, int phase) const {
    return std::llround((static_cast<double>(period) + static_cast<double>(phase) / per_) * period_s_ / dt_s_);
  }
  struct Info {
    double period = -1, time_s = 0, plate_m = 0, phase_deg = 0;  // period -1: empty
  };
  static constexpr std::size_t kValues = 5;  // x, y, z, r, speed
  int per_ = 1, kept_ = 1;
  double period_s_ = 1, dt_s_ = 1;
  std::size_t n_ = 0;
  std::int64_t period_ = 0;  // the next instant: this period's phase_-th
  int phase_ = 0;
  std::vector<Info> info_;
  std::vector<double> values_;
};

}  // namespace shakedem
