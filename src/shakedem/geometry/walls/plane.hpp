// A plane wall: the half-space boundary n . x = offset + s, n the unit normal
// into the region of the grains, s the drive's displacement along n. A grain
// of radius R at x is at distance d = n . x - (offset + s) from it and
// overlaps it by xi = R - d [m]; the contact normal from grain to wall is -n.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include "shakedem/base/error.hpp"
#include "shakedem/base/vec.hpp"
#include "shakedem/geometry/walls/surface.hpp"

namespace shakedem {

template <int D>
struct Plane;
template <int D>
struct Plane {
  static constexpr const char* keyword = "plane";
  Vec<D> normal{};      // unit normal into the grains' side
  double offset_m = 0;  // n . x of the surface at s = 0 [m]

  void validate(const std::string& key) const {
    const double len = norm(normal);
    if (!(std::abs(len - 1.0) < 1e-12)) parameter_fail(key + ".normal", len, "", "must be a unit vector (length 1)");
    require_finite(key + ".offset_m", offset_m, "m");
  }
  // The same plane in 3D space (a 2D plane is a line in the x-y plane).
  Plane<3> to3() const {
    Plane<3> p;
    for (int d = 0; d < D; ++d) p.normal[d] = normal[d];
    p.offset_m = offset_m;
    return p;
  }
  // The drive moves the plane along its normal.
  Vec<D> motion_axis() const { return normal; }

  // The plane displaced by s [m]: what the force loops evaluate.
  struct Placed {
    Vec<D> n;
    double level;  // n . x of the surface [m]
    double distance(const Vec<D>& x) const { return dot(n, x) - level; }
    // Distance d [m] and the unit normal into the grains' side at the contact.
    double probe(const Vec<D>& x, Vec<D>& inward) const {
      inward = n;
      return dot(n, x) - level;
    }
  };
  Placed placed(double s) const { return {normal, offset_m + s}; }

  // Vertical normal: a floor, a plate or a lid, met along the vertical axis.
  bool vertical() const {
    for (int d = 0; d < D - 1; ++d)
      if (normal[d] != 0.0) return false;
    return true;
  }
  // Horizontal normal: a side wall.
  bool horizontal() const { return normal[D - 1] == 0.0; }

  // The surface at displacement s inside `box`, in a simulation of
  // `dimension`: in 2D the segment of the line in the x-y rectangle; in 3D,
  // for a normal along an axis, the rectangle across the box (an oblique
  // plane in 3D draws nothing).
  void surface(double s, const Bounds& box, int dimension, WallMesh& mesh) const {
    const double level = offset_m + s;
    if (dimension == 2) {
      const double nx = normal[0], ny = normal[1];
      const double cx = nx * level, cy = ny * level;  // the point of the line nearest the origin
      const double tx = -ny, ty = nx;                 // along the line
      double s0 = -INFINITY, s1 = INFINITY;
      auto slab = [&](double c, double t, double lo, double hi) {
        if (std::abs(t) < 1e-15) return c >= lo && c <= hi;
        double a = (lo - c) / t, z = (hi - c) / t;
        if (a > z) std::swap(a, z);
        s0 = std::max(s0, a), s1 = std::min(s1, z);
        return s0 <= s1;
      };
      if (!slab(cx, tx, box.lo[0], box.hi[0]) || !slab(cy, ty, box.lo[1], box.hi[1])) return;
      const int k = static_cast<int>(mesh.points.size());
      mesh.points.push_back({cx + s0 * tx, cy + s0 * ty, 0.0});
      mesh.points.push_back({cx + s1 * tx, cy + s1 * ty, 0.0});
      mesh.cells.push_back({k, k + 1});
    } else if constexpr (D == 3) {
      int axis = -1;
      for (int d = 0; d < 3; ++d)
        if (std::abs(normal[d]) == 1.0) axis = d;
      if (axis < 0) return;
      const double at = normal[axis] * level;
      if (at < box.lo[static_cast<std::size_t>(axis)] || at > box.hi[static_cast<std::size_t>(axis)]) return;
      const int a = (axis + 1) % 3, b = (axis + 2) % 3;
      const int k = static_cast<int>(mesh.points.size());
      for (int corner = 0; corner < 4; ++corner) {
        Point3 p{};
        p[static_cast<std::size_t>(axis)] = at;
        const bool ua = corner == 1 || corner == 2, ub = corner >= 2;
        p[static_cast<std::size_t>(a)] = ua ? box.hi[static_cast<std::size_t>(a)] : box.lo[static_cast<std::size_t>(a)];
        p[static_cast<std::size_t>(b)] = ub ? box.hi[static_cast<std::size_t>(b)] : box.lo[static_cast<std::size_t>(b)];
        mesh.points.push_back(p);
      }
      mesh.cells.push_back({k, k + 1, k + 2, k + 3});
    }
  }
  // Widens `box` to hold the wall where it is axis-aligned (the others are unbounded).
  void widen(double s, Bounds& box) const {
    for (int d = 0; d < D; ++d)
      if (std::abs(normal[d]) == 1.0) {
        const double at = normal[d] * (offset_m + s);
        box.lo[static_cast<std::size_t>(d)] = std::min(box.lo[static_cast<std::size_t>(d)], at);
        box.hi[static_cast<std::size_t>(d)] = std::max(box.hi[static_cast<std::size_t>(d)], at);
      }
  }
};

}  // namespace shakedem
