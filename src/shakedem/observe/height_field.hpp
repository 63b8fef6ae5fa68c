// The surface height field of a 3D layer seen from above, h(x, y): the grains'
// mean height over each column of a square grid on the floor, the quantity the
// pattern experiments image (Melo, Umbanhowar & Swinney, PRL 72, 172 (1994);
// Bizon et al., PRL 80, 57 (1998), Fig. 1).
//
// The floor [0, W] x [0, W] is cut into nx x nx square cells of side c = W / nx
// [m]. Each grain adds its volume V_i [m^3] to the four cells whose centres
// surround its centre, with the bilinear (cloud-in-cell) weights of its offset
// from them (Hockney & Eastwood, Computer Simulation Using Particles (1988),
// section 5-3; at the walls a weight beyond the grid goes to the edge cell), so
// that a grain moving across the floor moves its share smoothly:
//   h(x_c) = sum_i w_ic V_i z_i / sum_i w_ic V_i                      [m]
// with z_i the centre's height above the floor. A cell that holds no grain
// takes the mean of the cells that do (it carries no pattern).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace shakedem {

struct HeightGrid {
  std::size_t n = 0;   // cells along x and along y
  double cell_m = 0;   // their side [m]
  std::size_t cells() const { return n * n; }
};

// h on `grid` from n grains at (x[i], y[i]) [m], their heights above the floor
// z_above[i] [m] and their volumes volume[i] [m^3], into `h` (grid.cells(),
// row-major in y: h[iy * n + ix]); `weight` is scratch of the same size (kept
// by the caller: nothing is allocated here).
inline void height_field(const HeightGrid& grid, std::size_t n, const double* x, const double* y,
                         const double* z_above, const double* volume, std::vector<double>& h,
                         std::vector<double>& weight) {
  std::fill(h.begin(), h.end(), 0.0);
  std::fill(weight.begin(), weight.end(), 0.0);
  const auto nc = static_cast<double>(grid.n);
  const auto last = static_cast<std::ptrdiff_t>(grid.n) - 1;
  for (std::size_t i = 0; i < n; ++i) {
    // Offsets in cells from the centre of cell 0.
    const double u = std::clamp(x[i] / grid.cell_m - 0.5, 0.0, nc - 1.0);
    const double v = std::clamp(y[i] / grid.cell_m - 0.5, 0.0, nc - 1.0);
    const auto ix = static_cast<std::ptrdiff_t>(u), iy = static_cast<std::ptrdiff_t>(v);
    const double fu = u - static_cast<double>(ix), fv = v - static_cast<double>(iy);
    const std::ptrdiff_t jx = std::min(ix + 1, last), jy = std::min(iy + 1, last);
    const auto add = [&](std::ptrdiff_t cx, std::ptrdiff_t cy, double w) {
      const auto c = static_cast<std::size_t>(cy) * grid.n + static_cast<std::size_t>(cx);
      weight[c] += w * volume[i];
      h[c] += w * volume[i] * z_above[i];
    };
    add(ix, iy, (1.0 - fu) * (1.0 - fv));
    add(jx, iy, fu * (1.0 - fv));
    add(ix, jy, (1.0 - fu) * fv);
    add(jx, jy, fu * fv);
  }
  double sum = 0;
  std::size_t held = 0;
  for (std::size_t c = 0; c < h.size(); ++c)
    if (weight[c] > 0) h[c] /= weight[c], sum += h[c], ++held;
  const double mean = held > 0 ? sum / static_cast<double>(held) : 0.0;
  for (std::size_t c = 0; c < h.size(); ++c)
    if (!(weight[c] > 0)) h[c] = mean;
}

}  // namespace shakedem
