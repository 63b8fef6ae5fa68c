// The tables of `shakedem states` (one row per point; docs/model.md section 18):
//   states.csv: gamma, grains (N), frequency_hz, amplitude_m, layers (a bed's
//     depth N d^(D-1) / S, a column's N), state (solid, bouncing, aperiodic; a
//     bed's gas, convection, leidenfrost or undulations first), period_drive_periods
//     (of the centre of mass: 1, 2, 4, 8; 0 aperiodic or solid), verdict_measure,
//     verdict_value, verdict_noise, verdict_threshold (what decided the state: a
//     column of this table, or fN_line_m, the amplitude of the f/N lines' most
//     significant one [m], its band's noise floor [m] and the amplitude its
//     threshold asks [m]; the noise empty where none is estimated),
//     harmonic_fraction (the variance on the period lines), f2_power_over_noise,
//     f2_threshold, f4_..., f8_... (each family's most significant line: its power
//     over its band's median and the factor its false-alarm probability asks; empty
//     where the window does not test it), subharmonic_ratio (|c(f/2)| / |c(f)| of the
//     centre of mass height), com_amplitude_f_m, com_amplitude_f2_m,
//     com_amplitude_f4_m, takeoffs, takeoff_phase_mean_rad, takeoff_spread_rad (the
//     circular standard deviation), takeoff_q90_p1_rad, takeoff_q90_p2_rad,
//     takeoff_q90_p4_rad (the 90 % quantile of |phi_k - phi_{k-n}|), airborne_fraction,
//     max_packing (a bed's densest bin; empty for a column), densest_height_m
//     (its height above the floor; both of the time average), peak_packing (each
//     sample's densest bin, averaged over the samples), inversion_contrast (the
//     least packing below the densest bin / its own, per phase bin: the largest),
//     inverted_fraction (of the samples whose own profile is inverted), circulation_left_m2_s, circulation_right_m2_s (a bed's
//     time-averaged mean flow about each half, anticlockwise), roll_speed_m_s
//     (their mean speed around the loops), thermal_speed_m_s (sqrt of the
//     mass-weighted mean granular temperature there), undulation_alternation
//     and undulation_amplitude_m (the height profile at the periods' starts:
//     -corr(d_k, d_k+1) and its rms deviation), inelastic_ball_state,
//     inelastic_ball_period, steps, circulation_left_block_mean_m2_s,
//     circulation_left_block_se_m2_s, circulation_right_block_mean_m2_s,
//     circulation_right_block_se_m2_s (the circulations' means over blocks of whole
//     periods and their standard errors), convection_t_threshold (the Student-t
//     factor of the convection verdict), convection_rolls (1 or 2; 0 none), pattern
//     (a 3D bed's surface pattern: flat, stripes, squares, hexagons, disordered;
//     empty for 2D and columns), pattern_period_drive_periods (2 or 4; 0 none),
//     pattern_wavelength_m, pattern_coherence, pattern_coherence_se,
//     pattern_coherence_threshold (the field's repetition at that period, its
//     blocks' standard error, the value it must reach), pattern_order_2,
//     pattern_order_4, pattern_order_6 (the angular harmonics on the dominant
//     ring), pattern_ring_cycles (its wavenumber in cycles across the box),
//     pattern_amplitude_m (the pattern's rms height), pattern_phase_rad (the
//     start of the quarter period it was seen at; 0: the plate at its top),
//     wall_time_s
//   takeoff.csv: gamma, grains, frequency_hz, model (column or bed, or inelastic_ball), period (0 =
//     the first observed), takeoff_phase_rad; periods without a take-off are left out.
//   profiles.csv (beds): gamma, grains, frequency_hz, height_m (a bin's centre above the floor),
//     packing_fraction (time-averaged over the observed samples), packing_phase_0 ..
//     packing_phase_K-1 (averaged over the samples of phase bin k of the drive, phases
//     [2 pi k / K - pi, 2 pi (k + 1) / K - pi), the plate at its top at 0).
//   fields/P.vti (beds): the time-averaged coarse-grained fields;
//     fields/P.pvd with fields/P/phase_NN.vti: per drive phase bin, its
//     timestep the bin's centre as a time from the plate's top [s]; P is
//     fields_name (gamma, grains and the held f or A).
// Numbers in shortest round-trip form; the rows of a point are keyed by their
// first three fields (gamma, grains, frequency_hz: the point), which a rerun
// reads back to keep finished points.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "shakedem/experiment/states/states.hpp"

namespace shakedem {

inline constexpr const char* kStatesCsvHeader =
    "gamma,grains,frequency_hz,amplitude_m,layers,state,period_drive_periods,verdict_measure,verdict_value,"
    "verdict_noise,verdict_threshold,harmonic_fraction,f2_power_over_noise,f2_threshold,f4_power_over_noise,"
    "f4_threshold,f8_power_over_noise,f8_threshold,subharmonic_ratio,com_amplitude_f_m,"
    "com_amplitude_f2_m,com_amplitude_f4_m,takeoffs,takeoff_phase_mean_rad,takeoff_spread_rad,takeoff_q90_p1_rad,"
    "takeoff_q90_p2_rad,takeoff_q90_p4_rad,airborne_fraction,max_packing,densest_height_m,peak_packing,"
    "inversion_contrast,inverted_fraction,circulation_left_m2_s,"
    "circulation_right_m2_s,roll_speed_m_s,thermal_speed_m_s,undulation_alternation,undulation_amplitude_m,"
    "inelastic_ball_state,inelastic_ball_period,steps,circulation_left_block_mean_m2_s,"
    "circulation_left_block_se_m2_s,circulation_right_block_mean_m2_s,circulation_right_block_se_m2_s,"
    "convection_t_threshold,convection_rolls,pattern,pattern_period_drive_periods,pattern_wavelength_m,"
    "pattern_coherence,pattern_coherence_se,pattern_coherence_threshold,pattern_order_2,pattern_order_4,"
    "pattern_order_6,pattern_ring_cycles,pattern_amplitude_m,pattern_phase_rad,wall_time_s";
inline constexpr const char* kTakeoffCsvHeader = "gamma,grains,frequency_hz,model,period,takeoff_phase_rad";
// profiles.csv's header for K phase bins.
std::string profiles_csv_header(int phase_bins);

std::string states_csv_row(const StatePoint& p);    // one line
// Its lines; `model` names the simulated system (column or bed).
std::string takeoff_csv_rows(const StatePoint& p, const char* model = "column");
std::string profile_csv_rows(const StatePoint& p);  // its lines (none for a column)

// published_boundaries.csv: the rows of experiment/states/published.hpp, for
// the state diagram (label, transition, gamma, precision, layers_min,
// layers_max, conditions, source, address, shakedem_measure).
inline constexpr const char* kPublishedCsvHeader =
    "label,transition,gamma,precision,layers_min,layers_max,conditions,source,address,shakedem_measure";
std::string published_boundaries_csv();

// A point's key as its rows begin: "gamma,grains,frequency_hz" as written.
std::string point_key(double gamma, int grains, double frequency_hz);
inline std::string point_key(const StatePoint& p) { return point_key(p.gamma, p.grains, p.frequency_hz); }
// The name of a bed point's fields (without .vti): gamma_G_grains_N_f_F when
// the frequency is held, gamma_G_grains_N_A_A when the amplitude is.
std::string fields_name(double gamma, int grains, bool hold_frequency, double held);

// The rows of an earlier table by their point (the first three fields as
// written): every line of `path` after the header, grouped. Empty if there is
// no file; a ParameterError naming the file if its header is not `header`.
std::map<std::string, std::string> rows_by_point(const std::filesystem::path& path, const std::string& header);

}  // namespace shakedem
