// A 3D bed's surface as `shakedem states` writes it into each point's folder
// (DIR/fields/POINT/, docs/model.md section 18.7, docs/figures.md): the height
// field the papers print and the power spectrum its pattern verdict judged,
// both from the point's own numbers (experiment/states/pattern.hpp), never
// computed again. Lines starting with # say what the columns hold.
//   surface_height.csv:   x_m,y_m,h_m,pattern_m, one row per cell (n x n, x
//       fastest): the cell's centre; h_m the grains' height above the floor
//       less its mean over the cells, at the verdict's quarter of the last
//       observed period (StatePoint::surface_m); pattern_m the demodulated
//       pattern P (f/4: its first quadrature) [m]
//   surface_spectrum.csv: qx_cycles,qy_cycles,power_m2, one row per bin (n x n,
//       q from -n/2 + 1 to n/2, qx fastest): q in cycles across the box (q / W
//       in 1/m), S(q) [m^2]; the dominant ring and wavelength in its header
#pragma once

#include <string>

#include "shakedem/experiment/states/states.hpp"

namespace shakedem {

inline constexpr const char* kSurfaceHeightCsv = "surface_height.csv";
inline constexpr const char* kSurfaceSpectrumCsv = "surface_spectrum.csv";
inline constexpr const char* kSurfaceHeightCsvHeader = "x_m,y_m,h_m,pattern_m";
inline constexpr const char* kSurfaceSpectrumCsvHeader = "qx_cycles,qy_cycles,power_m2";

// Whether the point has a surface to write (a 3D bed whose pattern was judged).
bool has_surface(const StatePoint& p);

std::string surface_height_csv(const StatePoint& p);
std::string surface_spectrum_csv(const StatePoint& p);

}  // namespace shakedem
