#include "shakedem/experiment/column/time_series.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>

#include "shakedem/base/atomic_file.hpp"
#include "shakedem/observe/sampler.hpp"

namespace shakedem {
namespace {

// The columns of series.csv, in order.
constexpr auto kSeriesColumns =
    std::to_array<std::string_view>({"time_s", "plate_y_m", "y{}_m", "top_overlap_m", "top_force_n", "kinetic_energy_j",
                                     "potential_energy_j", "com_height_m"});

}  // namespace

SeriesSummary write_time_series(const Scenario& sc, const Drive& drive, double duration_s,
                                const std::filesystem::path& csv_path, const std::atomic<bool>* cancel,
                                const std::vector<FrameRequest>& frames, const CheckpointPlan& ck) {
  require_positive("--duration", duration_s, "s");
  ColumnSpec spec = sc.model.column;
  spec.plate_drive = drive;
  Simulation<2> sim(sc.model.sim, {spec.material});
  build_column(sim, spec, column_equilibrium_overlaps(spec, sc.model.sim.gravity_m_s2));
  SeriesSummary sum;
  Checkpointer checkpoints(ck, sc.model.sim.dt_s);
  const CheckpointReader* from = checkpoints.resume();
  sum.report = from ? sim.resume(*from) : sim.initialize();
  const std::int64_t steps = sim.steps_until(duration_s, "--duration");  // checked before a file is opened

  TempFile f = output_temp_file(csv_path, "--out");
  const auto every = std::max<std::int64_t>(1, std::llround(sc.output_interval_s / sim.dt()));
  const Sampler<2> sampler(sim, kSeriesColumns, every);
  std::uint32_t crc = 0;  // of every byte written to f
  std::int64_t bytes = 0;
  auto put = [&](std::string_view text) {
    if (std::fwrite(text.data(), 1, text.size(), f.get()) != text.size())
      write_failed(csv_path);
    crc = crc32_of(text, crc);
    bytes += static_cast<std::int64_t>(text.size());
  };
  if (from) {
    // The rows up to the checkpoint, as they are in the table, checked.
    sum.resumed_at_step = sim.step_count();
    sum.rows = from->i64("column.rows");
    const std::int64_t keep = from->i64("column.series_bytes");
    const std::string old = read_prefix(csv_path, keep);
    if (static_cast<std::int64_t>(old.size()) != keep || crc32_of(old) != from->i64("column.series_crc32"))
      from->fail(fmt::format("{} does not hold the {} bytes of rows it had at the checkpoint", csv_path.string(), keep));
    put(old);
    const std::vector<double> sep = from->f64s("column.first_separation", 5);
    sum.first_separation = {sep[0] != 0.0, sep[1], sep[2], sep[3], sep[4]};
    checkpoints.resumed_at(sim.step_count());
  } else {
    put(sampler.header());
  }

  std::string line;
  auto write_row = [&](const Simulation<2>& s) {
    line.clear();
    sampler.append_row(s, line);
    put(line);
    ++sum.rows;
  };
  auto checkpoint = [&](const Simulation<2>& s) {
    if (!checkpoints.active()) return;
    f.publish();
    checkpoints.write(s, [&](CheckpointWriter& w) {
      w.put_int("column.rows", sum.rows);
      w.put_int("column.series_bytes", bytes);
      w.put_int("column.series_crc32", crc);
      const Separation& p = sum.first_separation;
      w.put("column.first_separation",
            std::vector<double>{p.detached ? 1.0 : 0.0, p.time_s, p.frequency_hz, p.phase_rad, p.plate_acceleration_m_s2});
    });
  };
  // Frame requests as step numbers: the step nearest to each time, and a stride.
  struct FrameSteps {
    std::vector<std::int64_t> at;
    std::int64_t stride = 0;
  };
  std::vector<FrameSteps> frame_steps;
  for (const FrameRequest& r : frames) {
    FrameSteps fs;
    for (double t : r.times_s) fs.at.push_back(std::llround(t / sim.dt()));
    std::sort(fs.at.begin(), fs.at.end());
    fs.at.erase(std::unique(fs.at.begin(), fs.at.end()), fs.at.end());
    if (r.every_s > 0.0) fs.stride = std::max<std::int64_t>(1, std::llround(r.every_s / sim.dt()));
    frame_steps.push_back(std::move(fs));
  }
  auto emit_frames = [&](const Simulation<2>& s) {
    const std::int64_t k = s.step_count();
    for (std::size_t r = 0; r < frames.size(); ++r) {
      const FrameSteps& fs = frame_steps[r];
      const bool wanted = (fs.stride > 0 && k % fs.stride == 0) || std::binary_search(fs.at.begin(), fs.at.end(), k);
      if (wanted && frames[r].sink) frames[r].sink(capture_frame(s));
    }
  };

  if (!from) {
    write_row(sim);
    emit_frames(sim);
  }
  sim.run(steps, [&](const Simulation<2>& s) {
    if (!sum.first_separation.detached) {
      if (top_overlap_m(s) < 0.0) {
        Separation& sep = sum.first_separation;
        sep.detached = true;
        sep.time_s = s.time();
        sep.frequency_hz = drive.frequency_hz(s.time());
        sep.phase_rad = std::fmod(drive.phase(s.time()), 2.0 * std::numbers::pi);
        sep.plate_acceleration_m_s2 = drive.at(s.time()).acceleration_m_s2;
      }
    }
    if (!frames.empty()) emit_frames(s);
    if (sampler.due(s)) {
      write_row(s);
      if (cancel && cancel->load(std::memory_order_relaxed)) {
        sum.interrupted = true;
        checkpoint(s);
        return false;
      }
    }
    if (checkpoints.due(s.step_count())) checkpoint(s);
    return true;
  });
  sum.steps = sim.step_count();
  if (checkpoints.scheduled() && checkpoints.last_step() != sim.step_count()) checkpoint(sim);
  sum.checkpoints = checkpoints.written();
  f.commit();
  return sum;
}

}  // namespace shakedem
