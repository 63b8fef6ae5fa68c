// A scenario: plain data describing one experiment (a vibrated column, a
// vibrated bed or a head-on collision of two grains) and how to probe it; io/scenario.hpp reads and writes it as
// TOML. SI units; every key carries its unit in its name.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "shakedem/experiment/bed/bed.hpp"
#include "shakedem/experiment/collision/collision.hpp"
#include "shakedem/experiment/column/onset.hpp"

namespace shakedem {

// The experiments a scenario file can hold ([experiment] kind).
inline constexpr const char* kExperimentColumn = "column";
inline constexpr const char* kExperimentBed = "bed";
inline constexpr const char* kExperimentCollision = "collision";
inline std::string experiment_keywords() { return "column, bed, collision"; }
// At most this many impact speeds in one collision scenario ([collision] speeds_m_s).
inline constexpr std::size_t kMaxCollisionSpeeds = 1000;

// The bed's run (`run`): the drive frequency and the run length.
struct BedRunSpec {
  double frequency_hz = 20.0;  // drive frequency f [Hz]
  double duration_s = 0.5;     // run length, envelope included [s]
};

// The collision ([collision]): two equal grains of the shared material meet
// head-on under the shared [contact] laws and [integrator].
struct CollisionScenario {
  double speed_m_s = 0.1;            // impact (relative) speed v [m/s]
  std::vector<double> speeds_m_s;    // several impact speeds [m/s] (a curve); empty: speed_m_s alone
  double radius_m = 12.5e-3;         // R of both grains [m]
  double steps_per_contact = 2000;   // with integrator.dt_s = 0: dt = elastic contact time / this [-]
  // The speeds simulated: speeds_m_s, or speed_m_s alone.
  std::vector<double> speeds() const { return speeds_m_s.empty() ? std::vector<double>{speed_m_s} : speeds_m_s; }
};

struct Scenario {
  std::string source = "built-in default (the paper's Table 1)";
  std::string experiment = kExperimentColumn;  // column, bed or collision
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
  // The collision ([collision]); its material is model.column.material, its
  // laws model.sim.contact, its integrator model.sim (dt_s = 0: from steps_per_contact).
  CollisionScenario collision{};
  bool is_bed() const { return experiment == kExperimentBed; }
  bool is_collision() const { return experiment == kExperimentCollision; }
};

// The collision of a collision scenario at impact speed v [m/s].
inline CollisionSpec collision_spec(const Scenario& s, double speed_m_s) {
  CollisionSpec c;
  c.speed_m_s = speed_m_s;
  c.radius_m = s.collision.radius_m;
  c.material = s.model.column.material;
  c.contact = s.model.sim.contact;
  c.integrator = s.model.sim.integrator;
  c.gear_c0 = s.model.sim.gear_c0;
  c.dt_s = s.model.sim.dt_s;
  c.steps_per_contact = s.collision.steps_per_contact;
  return c;
}

}  // namespace shakedem
