// The column's scenario: plain data describing a vibrated column and how to
// probe it (io/scenario.hpp reads and writes it as TOML).
#pragma once

#include <string>

#include "shakedem/experiment/column/onset.hpp"

namespace shakedem {

struct Scenario {
  std::string source = "built-in default (the paper's Table 1)";
  ColumnModel model{};
  double amplitude_m = 1e-3;         // plate amplitude A
  OnsetOptions onset{};
  double output_interval_s = 1e-4;   // `run`: time between rows of series.csv
  // Dissipation given as a restitution at a reference speed (hertz_brilliantov):
  // converted to A_d by the restitution theory; 0 = A_d given directly.
  double restitution = 0.0;
  double restitution_speed_m_s = 0.0;
};

}  // namespace shakedem
