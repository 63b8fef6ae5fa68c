// Plane walls. A wall is the half-space boundary n . x = offset + s(t), with n
// the unit normal pointing into the region where the grains live and s(t) the
// displacement of an optional drive along n. A grain of radius R at x overlaps
// the wall by xi = R - (n . x - offset - s(t)).
#pragma once

#include <cmath>
#include <string>

#include "shakedem/base/error.hpp"
#include "shakedem/base/vec.hpp"
#include "shakedem/geometry/drive.hpp"

namespace shakedem {

template <int D>
struct Wall {
  std::string name;
  Vec<D> normal{};      // unit normal into the grains' side
  double offset_m = 0;  // n . x of the wall at s = 0
  Drive drive{};        // motion along the normal (kind none: fixed)
  int material = 0;     // index into the simulation's material table

  void validate() const {
    const double len = norm(normal);
    if (!(std::abs(len - 1.0) < 1e-12))
      parameter_fail("wall." + name + ".normal", len, "", "must be a unit vector (length 1)");
    require_finite("wall." + name + ".offset_m", offset_m, "m");
  }
};

// The floor or vibrating plate y = offset + s(t), normal +y (last axis up).
template <int D>
Wall<D> horizontal_plate(std::string name, double height_m, Drive drive = {}) {
  Wall<D> w;
  w.name = std::move(name);
  w.normal[D - 1] = 1.0;
  w.offset_m = height_m;
  w.drive = drive;
  return w;
}

// A fixed side wall x_axis = position, facing +axis (sign = +1) or -axis (sign = -1).
template <int D>
Wall<D> side_wall(std::string name, int axis, double position_m, double sign) {
  Wall<D> w;
  w.name = std::move(name);
  w.normal[axis] = sign;
  w.offset_m = sign * position_m;
  return w;
}

}  // namespace shakedem
