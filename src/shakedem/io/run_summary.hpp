// What a run or a reproduction folder says about itself, as JSON next to its
// tables: DIR/run.json (`shakedem run`) and DIR/reproduce.json (`shakedem
// reproduce`). `shakedem plot DIR` reads them back (flat objects of numbers,
// strings, booleans and null) to label the figures and write the report.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>

#include "shakedem/experiment/column/onset.hpp"

namespace shakedem {

struct RunSummary {
  int balls = 0;
  double amplitude_m = 0, frequency_hz = 0, duration_s = 0, dt_s = 0, gravity_m_s2 = 9.81;
  std::string protocol;
  double gamma = kNaN;  // A (2 pi f)^2 / g at full amplitude [-]
  std::int64_t rows = 0, steps = 0;
  bool interrupted = false;
  Separation separation{};  // the first one (detached = false: none)
  int snapshot_frames = 0;  // frames in frames.csv
  int vtk_frames = 0;       // frames in the ParaView series (0: none)
  std::string vtk_pvd;      // its .pvd, relative to the folder ("" : none)
  double wall_time_s = 0;
  std::string date_utc, version;
};

std::string run_summary_json(const RunSummary& r);
RunSummary read_run_summary(const std::filesystem::path& path);  // ParameterError naming the file

struct ReproduceInfo {
  std::string version, date_utc;
  double wall_time_s = 0;
  int points = 0, computed = 0, reused = 0;
  bool cancelled = false;
  std::string experiment;  // the file the measured points came from ("" : none)
};
std::string reproduce_info_json(const ReproduceInfo& r);
ReproduceInfo read_reproduce_info(const std::filesystem::path& path);

// A flat JSON object as key -> its value's text (strings unquoted, null "").
// ParameterError naming `source` if it is not one.
std::map<std::string, std::string> parse_flat_json(const std::string& text, const std::string& source);

// The time series (series.csv) in a few numbers, for the report.
struct SeriesDigest {
  std::int64_t rows = 0;
  double duration_s = 0;
  double max_top_gap_m = 0;       // largest gap between the top grain and the one below (the plate for N = 1)
  double time_of_max_gap_s = 0;
  double flight_fraction = 0;     // share of the rows with the top contact open
  double max_top_rise_m = 0;      // highest rise of the top grain above its start [m]
};
SeriesDigest read_series_digest(const std::filesystem::path& series_csv);

// Now as "2025-01-31 12:34:56 UTC".
std::string utc_now();

}  // namespace shakedem
