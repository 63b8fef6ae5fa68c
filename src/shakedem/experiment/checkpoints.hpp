// When a run writes its checkpoint, and what goes in besides the Simulation.
//
// A run with a plan writes DIR/checkpoint (atomically) at the first observed
// step at or after every multiple of interval_s of simulated time (counted in
// steps from t = 0, so a resumed run keeps the schedule), at the end of the
// run, and when it is interrupted. The file holds the Simulation's records
// (engine/checkpoint.hpp), the experiment's own (its tables so far) and the
// caller's (add_records: the scenario, frames, the version).
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>

#include "shakedem/base/checkpoint.hpp"
#include "shakedem/engine/simulation.hpp"
#include "shakedem/engine/steps.hpp"

namespace shakedem {

// The fewest steps between two scheduled checkpoints: each is a synced file
// of the whole state (a checkpoint every step made a run I/O-bound, issue 33).
inline constexpr std::int64_t kMinCheckpointSteps = 100;

struct CheckpointPlan {
  std::filesystem::path file;                          // empty: no checkpoints
  double interval_s = 0.0;                             // simulated time between two [s]; 0: end and interrupt only
  const CheckpointReader* resume = nullptr;            // continue the run it holds
  std::function<void(CheckpointWriter&)> add_records;  // the caller's records
  bool active() const { return !file.empty(); }
};

class Checkpointer {
 public:
  Checkpointer(const CheckpointPlan& plan, double dt_s) : plan_(plan) {
    if (plan_.active() && plan_.interval_s > 0.0) {
      require_positive("--checkpoint-interval", plan_.interval_s, "s");
      const double q = plan_.interval_s / dt_s;
      if (!(q >= static_cast<double>(kMinCheckpointSteps) && q <= static_cast<double>(kMaxRunSteps)))
        parameter_fail("--checkpoint-interval", plan_.interval_s, "s",
                       fmt::format("must be from {} to 10^12 time steps of dt = {:g} s, i.e. in [{:g}, {:g}] s",
                                   kMinCheckpointSteps, dt_s, static_cast<double>(kMinCheckpointSteps) * dt_s,
                                   static_cast<double>(kMaxRunSteps) * dt_s));
      every_ = std::llround(q);
    }
  }
  bool active() const { return plan_.active(); }
  // Whether checkpoints come on a schedule (then also one at the end).
  bool scheduled() const { return every_ > 0; }
  const CheckpointReader* resume() const { return plan_.resume; }
  // Whether an interval has ended at or before `step` since the last checkpoint.
  bool due(std::int64_t step) const { return plan_.active() && every_ > 0 && step / every_ > last_ / every_; }
  // Writes the checkpoint of `sim` now: its records, own(w), the caller's.
  template <int D, class Own>
  void write(const Simulation<D>& sim, Own&& own) {
    if (!plan_.active()) return;
    CheckpointWriter w;
    sim.save(w);
    own(w);
    if (plan_.add_records) plan_.add_records(w);
    w.save(plan_.file);
    last_ = sim.step_count();
    ++written_;
  }
  // Starts the schedule at the resumed step (no checkpoint is due for it).
  void resumed_at(std::int64_t step) { last_ = step; }
  std::int64_t last_step() const { return last_; }
  int written() const { return written_; }

 private:
  CheckpointPlan plan_;
  std::int64_t every_ = 0;  // steps between two; 0: none on a schedule
  std::int64_t last_ = 0;   // the step of the last one written (or resumed from)
  int written_ = 0;
};

}  // namespace shakedem
