// A scenario: plain data describing one experiment (a vibrated column or a
// vibrated bed) and how to probe it; io/scenario.hpp reads and writes it as
// TOML. SI units; every key carries its unit in its name.
#pragma once

#include <string>

#include "shakedem/experiment/bed/bed.hpp"
#include "shakedem/experiment/column/onset.hpp"

namespace shakedem {

// The experiments a scenario file can hold ([experiment] kind).
inline constexpr const char* kExperimentColumn = "column";
inline constexpr const char* kExperimentBed = "bed";
inline std::string experiment_keywords() { return "column, bed"; }

// The bed's run (`run`): the drive frequency and the run length.
struct BedRunSpec {
  double frequency_hz = 20.0;  // drive frequency f [Hz]
  double duration_s = 0.5;     // run length, envelope included [s]
};

struct Scenario {
  std::string source = "built-in default (the paper's Table 1)";
  std::string experiment = kExperimentColumn;  // column or bed
  // The column, and what column and bed share: the grains' material
  // (model.column.material), the contact laws, dt, gravity (model.sim).
  ColumnModel model{};
  double amplitude_m = 1e-3;         // plate (floor) amplitude A [m]
  OnsetOptions onset{};
  double output_interval_s = 1e-4;   // `run`: time between rows of series.csv
  // Dissipation given as a restitution at a reference speed (hertz_brilliantov):
  // converted to A_d by the restitution theory (with the column's grains, or
  // the bed's smallest grains); 0 = A_d given directly.
  double restitution = 0.0;
  double restitution_speed_m_s = 0.0;
  bool dt_given = false;             // integrator.dt_s set by the file (else the experiment's default)
  // The bed ([bed], [bed_onset], [bed_run]); its material is model.column.material.
  BedSpec bed{};
  BedOnsetOptions bed_onset{};
  BedRunSpec bed_run{};
  bool is_bed() const { return experiment == kExperimentBed; }
};

}  // namespace shakedem
