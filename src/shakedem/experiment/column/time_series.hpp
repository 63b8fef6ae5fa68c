// `run`: one driven column, recorded as a time series (CSV, SI units in the
// header): time, plate height, every grain's height, the top contact's overlap
// and normal force, kinetic and potential energy, the centre of mass's height
// above the plate, one row per output interval. The columns are observables
// (observe/observables.hpp) written by a Sampler (observe/sampler.hpp).
// The file is written to a temporary name and renamed when the run ends, also
// when it is interrupted (the rows finished so far are kept).
//
// Frames (the whole column at one step: snapshots, ParaView output) are handed
// to the callers' sinks at chosen times and/or at a fixed interval; the run
// itself knows nothing of their file formats.
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <vector>

#include "shakedem/observe/frame.hpp"
#include "shakedem/experiment/checkpoints.hpp"
#include "shakedem/experiment/scenario.hpp"

namespace shakedem {

struct SeriesSummary {
  std::int64_t rows = 0;
  std::int64_t steps = 0;
  std::int64_t resumed_at_step = 0;  // 0: from the start
  int checkpoints = 0;               // written by this run
  bool interrupted = false;
  Separation first_separation{};  // first time the top overlap went negative (the run goes on)
  StartupReport report{};
};

// Frames at `times_s` (each at the step nearest to it; t = 0 is the start)
// and, if every_s > 0, every every_s from t = 0; `sink` receives each.
struct FrameRequest {
  std::vector<double> times_s;
  double every_s = 0.0;
  std::function<void(const Frame&)> sink;
};

// With checkpoints (experiment/checkpoints.hpp) the table is renamed into
// place at the first one and grows there, its rows up to the last checkpoint
// safe on disk; the checkpoint holds their byte count and CRC-32, and the
// first separation. Resumed (ck.resume), the run continues from the
// checkpoint's step to duration_s (the total from t = 0) and the table from
// the checkpoint's rows (the file's rows after them, written before a kill,
// are dropped): the same bytes as a run that never stopped.
SeriesSummary write_time_series(const Scenario& scenario, const Drive& drive, double duration_s,
                                const std::filesystem::path& csv_path, const std::atomic<bool>* cancel,
                                const std::vector<FrameRequest>& frames = {}, const CheckpointPlan& ck = {});

}  // namespace shakedem
