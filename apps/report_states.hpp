// A states folder as a report (apps/report_states.cpp): its figures and
// DIR/index.html from its tables, for `shakedem states` and `shakedem plot DIR`.
#pragma once

#include <exception>
#include <filesystem>
#include <vector>

#include "shakedem/io/plot.hpp"

namespace shakedem::cli {

struct StatesReport {
  std::vector<Figure> figures;   // drawn now
  std::vector<Figure> point_figures;  // each 3D point's states_pattern, in its folder (name: "fields/POINT/states_pattern")
  std::exception_ptr not_drawn;  // gnuplot's ToolError, if it failed (index.html is written all the same)
};

// The figures of DIR's tables (states.csv, takeoff.csv, a bed's profiles.csv,
// published_boundaries.csv) unless `figures` is false or the table has no row, and
// DIR/index.html: the figures, each point's verdict in words, a table of each point's
// parameters, state and the measure that decided it (value, noise, threshold), and
// links to the full tables. The titles name the grains and the held drive
// parameter (the frequency if `hold_frequency`, else the amplitude) of the rows.
// ParameterError for a states.csv whose header or rows are not the program's.
StatesReport write_states_report(const std::filesystem::path& dir, bool bed, bool hold_frequency, bool figures);

// Whether DIR is a states folder: states.csv with states_plan.txt.
bool is_states_folder(const std::filesystem::path& dir);

// `plot DIR` for a states folder: the figures (unless `figures` is false) and
// index.html again from its tables, scenario.toml (a column or a bed) and
// states_plan.txt (the held parameter), without simulating; published_boundaries.csv
// is written if it is missing. ParameterError for a folder that is not one;
// ToolError if gnuplot fails (index.html written).
std::vector<Figure> plot_states_folder(const std::filesystem::path& dir, bool figures = true);

}  // namespace shakedem::cli
