// What `shakedem reproduce`, `run` and `plot` write for people: the README.md
// next to the onset tables, the figures, and DIR/index.html, a self-contained
// report (figures, tables, every parameter with its unit, version, date, run
// time and a reading of the figures).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "shakedem/io/sweep.hpp"
#include "shakedem/io/experiment_data.hpp"
#include "shakedem/io/plot.hpp"

namespace shakedem::cli {

// The README.md of an onset sweep: `command` is reproduce (with its driven
// column in run/) or sweep (the onsets alone).
std::string reproduce_readme(const Scenario& s, const SweepOutcome& out, std::string_view command = "reproduce");

// The reading of the onset table, one plain-text bullet per item: how far
// below Gamma = 1 each column size and protocol separates, why the abrupt
// start differs, and how the measured points compare (if any).
std::vector<std::string> onset_reading(const std::vector<OnsetRow>& rows, double g, const ExperimentData* experiment);

// A whole file as text ("" if it cannot be read).
std::string read_text(const std::filesystem::path& p);
// Text made safe for HTML (escape::html: & < > " ' and control characters).
std::string html_escape(std::string_view s);

struct FolderReport {
  bool onset = false;               // DIR/onset.csv was found
  std::vector<std::string> runs;    // run folders found ("." and/or "run")
  std::vector<Figure> figures;      // drawn now (names relative to DIR)
  std::filesystem::path index;      // DIR/index.html
};

// Draws every figure the tables in DIR allow (onset.csv; series.csv and
// frames.csv in DIR or DIR/run) unless `figures` is false, and writes
// DIR/index.html. `experiment`: a measured-points file, validated and copied
// to DIR/experiment.csv; without it DIR/experiment.csv is used if present.
// ParameterError if DIR holds nothing to draw; ToolError if gnuplot fails.
FolderReport draw_folder(const std::filesystem::path& dir, const std::optional<std::filesystem::path>& experiment,
                         bool figures);

}  // namespace shakedem::cli
