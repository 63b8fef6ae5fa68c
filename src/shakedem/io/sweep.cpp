#include "shakedem/io/sweep.hpp"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>

#include "shakedem/base/atomic_file.hpp"
#include "shakedem/io/point_pool.hpp"

namespace shakedem {

namespace {

struct Point {
  int balls;
  double amplitude;
  Protocol protocol;
  bool matches(const OnsetResult& r) const {
    return r.balls == balls && r.amplitude_m == amplitude && r.protocol == protocol;
  }
};

// Column size, amplitude and protocol vary over the sweep: not part of its fingerprint.
std::string sweep_fingerprint(const Scenario& s) {
  Scenario copy = s;
  copy.model.column.balls = 1;
  copy.amplitude_m = 1.0;
  copy.onset.protocol = Protocol::ramp;
  return scenario_fingerprint(copy);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

SweepOutcome run_sweep(const Scenario& scenario, const SweepPlan& plan, const std::atomic<bool>& cancel,
                       const std::function<void(int, int, const OnsetRow&)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  // Each point once (`--balls 2,2` is one column size), in the plan's order.
  std::vector<Point> points;
  for (int n : plan.balls)
    for (double a : plan.amplitudes_m)
      for (Protocol p : plan.protocols)
        if (std::none_of(points.begin(), points.end(), [&](const Point& q) {
              return q.balls == n && q.amplitude == a && q.protocol == p;
            }))
          points.push_back({n, a, p});
  // A point's result travels as its onset.csv row (shortest round-trip numbers), so that
  // a row computed on another rank is the one computed here.
  const auto compute = [&](std::size_t k) {
    if (k >= points.size()) throw std::runtime_error("a point outside the plan: the ranks were given different plans");
    const Point& pt = points[k];
    Scenario sc = scenario;
    sc.model.column.balls = pt.balls;
    sc.onset.protocol = pt.protocol;
    sc.onset.cancel = &cancel;
    const auto start = std::chrono::steady_clock::now();
    OnsetRow row{find_onset(sc.model, pt.amplitude, sc.onset), 0.0};
    row.wall_time_s = seconds_since(start);
    return onset_csv({row});
  };
  SweepOutcome outcome;
  if (is_cluster_worker()) {  // another rank of mpirun: compute what rank 0 hands out, touch no file
    run_points({}, plan.jobs, cancel, compute, {});
    outcome.worker = true;
    return outcome;
  }

  open_result_folder(plan.out, "--out", *plan.kind, FolderOpen::fresh, plan.force);
  const auto scenario_path = plan.out / "scenario.toml";
  const auto csv_path = plan.out / "onset.csv";
  const std::string fingerprint = sweep_fingerprint(scenario);
  std::vector<std::optional<OnsetRow>> done(points.size());
  std::vector<OnsetRow> kept;  // finished rows of the folder outside this plan
  if (std::filesystem::exists(csv_path)) {
    std::ifstream in(scenario_path);
    std::stringstream old;
    old << in.rdbuf();
    // The same text, or a file written by an older version that reads back as the same scenario
    // (a key added since then takes its default; a comment may have changed).
    bool same = in && old.str() == fingerprint;
    if (in && !same) try {
        same = sweep_fingerprint(load_scenario(scenario_path)) == fingerprint;
      } catch (const ParameterError&) {
        same = false;
      }
    if (!same)
      throw ParameterError(fmt::format(
          "--out = {}: holds results of a different scenario ({} differs or is missing); choose another --out "
          "or remove the folder",
          plan.out.string(), scenario_path.string()));
    for (const OnsetRow& row : read_onset_csv(csv_path)) {
      bool planned = false;
      for (std::size_t k = 0; k < points.size() && !planned; ++k)
        if (points[k].matches(row.result)) {
          planned = true;
          if (!done[k]) done[k] = row, ++outcome.reused;
        }
      // A finished point of an earlier, larger plan stays in the folder's tables.
      if (!planned) kept.push_back(row);
    }
  }
  write_file_atomically(scenario_path, fingerprint);

  std::mutex mu;
  auto save = [&] {  // under mu
    std::vector<OnsetRow> rows;
    for (const auto& d : done)
      if (d) rows.push_back(*d);
    std::vector<OnsetRow> all = rows;
    all.insert(all.end(), kept.begin(), kept.end());
    write_file_atomically(csv_path, onset_csv(all));
    write_file_atomically(plan.out / "onset.json", onset_json(all));
    return rows;
  };
  {
    std::lock_guard lock(mu);
    save();
  }

  std::vector<std::size_t> todo;
  for (std::size_t k = 0; k < points.size(); ++k)
    if (!done[k]) todo.push_back(k);
  // Longest points first, so that the workers finish together: cost grows with
  // the column size and with the amplitude (lower frequencies, longer periods).
  // The results keep the plan's order.
  std::stable_sort(todo.begin(), todo.end(), [&](std::size_t a, std::size_t b) {
    if (points[a].balls != points[b].balls) return points[a].balls > points[b].balls;
    return points[a].amplitude > points[b].amplitude;
  });
  int finished = outcome.reused;
  const int total = static_cast<int>(points.size());
  const auto store = [&](std::size_t k, const std::string& text) {
    const std::vector<OnsetRow> rows = parse_onset_csv(text, "a computed point");
    if (rows.size() != 1) throw std::runtime_error("a computed point came back without its row");
    std::lock_guard lock(mu);
    done[k] = rows[0];
    ++finished;
    ++outcome.computed;
    save();
    if (progress) progress(finished, total, rows[0]);
  };
  run_points(todo, plan.jobs, cancel, compute, store);

  std::lock_guard lock(mu);
  outcome.rows = save();
  outcome.cancelled = outcome.rows.size() < points.size();
  outcome.wall_time_s = seconds_since(t0);
  return outcome;
}

}  // namespace shakedem
