// Onset results as tables: CSV (one row per point, a header with units), JSON
// (an array of objects), and Markdown (the paper's two figures as tables).
// read_onset_csv() reads back what write does, for resuming a sweep.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "shakedem/experiment/column/onset.hpp"

namespace shakedem {

struct OnsetRow {
  OnsetResult result;
  double wall_time_s = 0.0;  // time this point took [s]
};

std::string onset_csv(const std::vector<OnsetRow>& rows);
std::string onset_json(const std::vector<OnsetRow>& rows);
std::string onset_row_json(const OnsetRow& row);
// Reads a CSV written by onset_csv(); throws ParameterError naming the file and line if it is not one.
std::vector<OnsetRow> read_onset_csv(const std::filesystem::path& path);
// The same from text (onset_csv's output); `name` names it in messages.
std::vector<OnsetRow> parse_onset_csv(const std::string& text, const std::string& name);

// A detached point's f_c [Hz], A w_c^2 [m/s^2] and Gamma_c [-] for people, to the
// precision the search found them: to the leading digit of the last bracket
// [bracket_low_hz, f_c] (and of the same bracket in A w^2 and Gamma); without a
// bracket to 3, 3 and 4 decimals.
struct OnsetText {
  std::string frequency_hz, acceleration_m_s2, gamma;
};
OnsetText onset_text(const OnsetResult& r);

// Markdown tables: critical frequency, acceleration and Gamma per N, amplitude and protocol.
std::string onset_markdown_table(const std::vector<OnsetRow>& rows);

}  // namespace shakedem
