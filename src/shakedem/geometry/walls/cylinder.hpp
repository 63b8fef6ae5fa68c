// A vertical cylinder wall (3D only): the surface at distance R_c from the
// vertical axis through (x_c, y_c). Inside (a round container) the grains
// live at r = |x_h - c| < R_c, x_h the horizontal part of x: a grain of
// radius R is at distance d = R_c - r from the wall, which overlaps it by
// xi = R - d [m], along the inward normal -(x_h - c) / r. Outside (a pillar)
// d = r - R_c and the inward normal is +(x_h - c) / r. The drive moves the
// cylinder along its axis: that changes no distance, only the wall's
// velocity at the contact (the friction of a shaken container's wall).
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "shakedem/base/error.hpp"
#include "shakedem/base/vec.hpp"
#include "shakedem/geometry/walls/surface.hpp"

namespace shakedem {

template <int D>
struct Cylinder {
  static constexpr const char* keyword = "cylinder";
  double center_x_m = 0, center_y_m = 0;  // the axis [m]
  double radius_m = 0;                    // R_c [m]
  bool inside = true;                     // grains inside (a container) or outside (a pillar)

  void validate(const std::string& key) const {
    if constexpr (D != 3) keyword_fail(key + ".shape", keyword, "a cylinder wall needs dimension 3");
    require_finite(key + ".center_x_m", center_x_m, "m");
    require_finite(key + ".center_y_m", center_y_m, "m");
    require_positive(key + ".radius_m", radius_m, "m");
  }
  Cylinder<3> to3() const { return {center_x_m, center_y_m, radius_m, inside}; }
  Vec<D> motion_axis() const {
    Vec<D> up{};
    up[D - 1] = 1.0;
    return up;
  }

  struct Placed {
    double cx, cy, rc, sign;  // sign +1 inside, -1 outside
    double distance(const Vec<D>& x) const {
      const double hx = x[0] - cx, hy = x[1] - cy;
      return sign * (rc - std::sqrt(hx * hx + hy * hy));
    }
    double probe(const Vec<D>& x, Vec<D>& inward) const {
      const double hx = x[0] - cx, hy = x[1] - cy;
      const double r = std::sqrt(hx * hx + hy * hy);
      inward = Vec<D>{};
      if (r > 0.0) {  // on the axis the normal is undefined, and no grain smaller than R_c touches
        inward[0] = -sign * hx / r;
        inward[1] = -sign * hy / r;
      }
      return sign * (rc - r);
    }
  };
  Placed placed(double) const { return {center_x_m, center_y_m, radius_m, inside ? 1.0 : -1.0}; }

  // The surface across the box's height: kSegments quadrilaterals around the axis.
  static constexpr int kSegments = 48;
  void surface(double, const Bounds& box, int dimension, WallMesh& mesh) const {
    if (dimension != 3) return;
    if constexpr (D == 3) {
      const int k0 = static_cast<int>(mesh.points.size());
      for (int s = 0; s < kSegments; ++s) {
        const double phi = 2.0 * std::numbers::pi * s / kSegments;
        const double x = center_x_m + radius_m * std::cos(phi), y = center_y_m + radius_m * std::sin(phi);
        mesh.points.push_back({x, y, box.lo[2]});
        mesh.points.push_back({x, y, box.hi[2]});
      }
      for (int s = 0; s < kSegments; ++s) {
        const int a = k0 + 2 * s, b = k0 + 2 * ((s + 1) % kSegments);
        mesh.cells.push_back({a, b, b + 1, a + 1});
      }
    }
  }
  void widen(double, Bounds& box) const {
    box.lo[0] = std::min(box.lo[0], center_x_m - radius_m), box.hi[0] = std::max(box.hi[0], center_x_m + radius_m);
    box.lo[1] = std::min(box.lo[1], center_y_m - radius_m), box.hi[1] = std::max(box.hi[1], center_y_m + radius_m);
  }
};

}  // namespace shakedem
