// What a wall shape gives the pictures: its surface as a mesh in 3D space
// (2D simulations in the x-y plane, z = 0), clipped to a box fixed by the
// caller. Plain data, SI units; io/vtk.cpp writes it as a ParaView piece.
#pragma once

#include <array>
#include <vector>

namespace shakedem {

using Point3 = std::array<double, 3>;

// An axis-aligned box [lo, hi] [m].
struct Bounds {
  Point3 lo{}, hi{};
};

// Cells of a wall's surface: line segments (2D walls) or quadrilaterals (3D
// walls), each a list of indices into points.
struct WallMesh {
  std::vector<Point3> points;
  std::vector<std::vector<int>> cells;
};

}  // namespace shakedem
