// A sweep: the onset for every combination of column size, amplitude and
// protocol, in parallel over worker threads. Each point is an independent
// computation, so the numbers do not depend on the number of jobs.
//
// Results go to DIR/onset.csv and DIR/onset.json, rewritten atomically after
// every finished point, with DIR/scenario.toml recording the scenario. A rerun
// into the same DIR reads onset.csv and computes only what is missing (and
// refuses a DIR whose scenario differs). On cancellation (Ctrl-C) the running
// points stop, the finished ones stay on disk. Under mpirun the points are
// shared among the ranks (io/point_pool.hpp) and rank 0 alone writes DIR.
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <vector>

#include "shakedem/io/onset_table.hpp"
#include "shakedem/io/result_kinds.hpp"
#include "shakedem/io/scenario.hpp"

namespace shakedem {

struct SweepPlan {
  std::vector<int> balls;
  std::vector<double> amplitudes_m;
  std::vector<Protocol> protocols;
  int jobs = 0;  // 0: all cores
  std::filesystem::path out;
  const FolderKind* kind = &kSweepFolder;  // reproduce's folder holds more
  bool force = false;                      // --force: a folder of another kind loses its listed files
};

struct SweepOutcome {
  std::vector<OnsetRow> rows;  // every finished point of the plan, in plan order (DIR/onset.csv also keeps
                               // the finished rows of an earlier plan, after these)
  int computed = 0;            // points computed in this call
  int reused = 0;              // points read back from DIR/onset.csv
  bool cancelled = false;
  bool worker = false;         // this process was a rank > 0 of mpirun: it computed, rank 0 wrote
  double wall_time_s = 0.0;
};

// progress(done, total, row) is called (serialized) after each point.
SweepOutcome run_sweep(const Scenario& scenario, const SweepPlan& plan, const std::atomic<bool>& cancel,
                       const std::function<void(int, int, const OnsetRow&)>& progress);

}  // namespace shakedem
