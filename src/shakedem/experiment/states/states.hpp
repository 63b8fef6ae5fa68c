// Past the onset: what a driven column does at one point (Gamma, f, A), the
// measures behind its state, and the completely inelastic ball beside it
// (`shakedem states`, docs/model.md section 18).
//
// The column starts at rest in its static equilibrium; the plate's amplitude
// rises over ramp_periods (the drive envelope), then transient_periods pass
// unobserved, then observe_periods are observed:
//   - take-off: the bottom grain's contact force with the plate falls to zero
//     (it was > 0 the step before) and stays zero for a flight of at least
//     min_flight_periods (shorter gaps are the grain rattling on the plate);
//     per period k, the start of the longest such flight that starts in it,
//     as the phase w t - 2 pi k in [-pi, pi) (the plate is at its top at 0);
//   - the centre of mass height z(t), sampled samples_per_period times a
//     period: its Fourier amplitudes at f, f/2, f/4,
//       |c(nu)| = (2 / M) |sum_j (z_j - <z>) exp(-i 2 pi nu t_j)|   [m]
//     over the M samples of the observed periods (a whole number of 4 periods,
//     so each is a bin of the discrete transform);
//   - the airborne fraction: the observed steps without plate contact.
// The state follows from the take-off and the period of z(t) (states/classify.hpp,
// states/period.hpp).
//
// A bed (experiment/bed/) is observed the same way, its take-off being that
// of the whole bed (no grain touching the floor), and with its packing
// fraction profile against the height above the floor, time-averaged over the
// observed samples in bins of one mean grain diameter, and its coarse-grained
// fields over the vertical section (observe/fields.hpp: Gaussian kernel of
// width one mean radius, nodes one mean radius apart, in the floor's frame),
// time-averaged and in field_phases bins of the drive phase, with the
// circulation of the mean flow, its coarse-grained stress (kinetic at every
// sample, contact at stress_samples_per_period), and its height profile at the start of each
// period (its alternation: undulations). The verdicts, first that applies: gas,
// convection, Leidenfrost, undulations (classify_profile, classify_convection,
// classify_undulation), then the motion's (classify_motion). A 3D bed's surface
// height field h(x, y) (observe/height_field.hpp, cells one mean diameter
// wide) is taken at the first sample of each quarter of every observed period
// and judged for a pattern (states/pattern.hpp) at each of the four phases.
#pragma once

#include <atomic>
#include <cstdint>
#include <vector>

#include "shakedem/experiment/bed/bed.hpp"
#include "shakedem/experiment/scenario.hpp"
#include "shakedem/experiment/states/classify.hpp"
#include "shakedem/experiment/states/pattern.hpp"
#include "shakedem/observe/fields.hpp"

namespace shakedem {

struct StatesOptions {
  double ramp_periods = 10;        // drive envelope [drive periods]
  int transient_periods = 40;      // then unobserved [drive periods]
  int observe_periods = 64;        // then observed, a multiple of 4 [drive periods]
  int samples_per_period = 64;     // centre-of-mass samples [-]
  int field_phases = 8;            // bed: phase bins of the phase-resolved fields [-]
  // bed: the contact stress's samples per period, every (samples_per_period / this)-th sample;
  // 0: none. Each contact's line integral costs: a 3000-disc point took 6-12 % longer at 16
  // a period than at 4 (docs/model.md section 18.2) [-]
  int stress_samples_per_period = 4;
  int ball_periods = 400;          // the inelastic ball's run (at least observe_periods + 336); its last observe_periods are classified
  double min_flight_periods = 0.05;  // shortest flight taken for a take-off [drive periods] (shakedem's choice)
  const std::atomic<bool>* cancel = nullptr;  // set -> the point stops, Cancelled
};
void validate(const StatesOptions& o);

struct StatePoint {
  double gamma = 0, frequency_hz = 0, amplitude_m = 0;
  int grains = 0;                           // N: the column's balls or the bed's grains
  double layers = NAN;                      // a bed's depth in layers (bed.hpp `layers`); a column's N [-]
  MotionVerdict verdict{};                  // the motion's: take-off and the period of z(t)
  std::vector<double> takeoff_phase_rad;  // per observed period (NaN: none)
  double com_amplitude_f_m = 0, com_amplitude_f2_m = 0, com_amplitude_f4_m = 0;  // [m]
  double airborne_fraction = 0;                                               // [-]
  std::string state;                        // the verdict: the profile's or flow's (bed), else the motion's
  Evidence evidence;                        // what decided `state`
  std::vector<double> packing_profile;      // bed: packing fraction per height bin [-]
  // bed: the same per phase bin k of the drive, phases [2 pi k / K - pi, 2 pi (k + 1) / K - pi) [-]
  std::vector<std::vector<double>> phase_packing_profiles;
  double profile_bin_m = 0;                 // its bin height [m]
  double peak_packing = NAN;                // bed: each sample's densest bin, averaged over the samples [-]
  double inverted_fraction = NAN;           // bed: the samples whose profile is inverted (classify.hpp) [-]
  double inversion_contrast = NAN;          // bed: min below the densest bin / its packing, the phase bins' largest (for the reader) [-]
  Fields fields;                            // bed: time-averaged fields (empty grid for a column)
  std::vector<Fields> phase_fields;         // bed: per phase bin k, phases [2 pi k / K - pi, 2 pi (k + 1) / K - pi)
  double area_per_mass = NAN;               // bed: sum of grain areas (2D; volumes in 3D) / their mass [m^2/kg]
  Circulation circulation{};                // bed: of the time-averaged mean flow
  FlowNoise flow_noise{};                   // bed: the circulations over blocks of the window
  int convection_rolls = 0;                 // bed: 1 or 2 when the verdict is convection
  Undulation undulation{};                  // bed: the height profile's alternation at f/2
  // 3D bed: the surface height field's pattern (pattern.hpp), at the phase of
  // the strongest coherence among kPatternPhases; its cells' side [m]
  PatternVerdict pattern{};
  double pattern_phase_rad = NAN;
  double pattern_cell_m = NAN;
  // 3D bed: the height field at that quarter (its first sample) of the last observed
  // period, less its mean over the cells, surface_mean_m (the papers' snapshot) [m]
  std::vector<double> surface_m;
  double surface_mean_m = NAN;
  MotionVerdict ball{};                     // the inelastic ball at the same Gamma, from its height
  std::vector<double> ball_takeoff_phase_rad;  // its last observe_periods
  std::int64_t steps = 0;
  double wall_time_s = 0;
};

// One point of the scenario's column (its grains, laws, dt) at amplitude A [m]
// and frequency f [Hz]; the inelastic ball is added by add_inelastic_ball.
StatePoint column_state(const Scenario& s, double amplitude_m, double frequency_hz, const StatesOptions& o);

// One point of a bed: the settled bed `b` of model `m` driven at A [m], f [Hz].
StatePoint bed_state(const BedModel& m, const SettledBed& b, double amplitude_m, double frequency_hz,
                     const StatesOptions& o);

// The inelastic ball's part of a point alone (no simulation).
void add_inelastic_ball(StatePoint& p, const StatesOptions& o);

}  // namespace shakedem
