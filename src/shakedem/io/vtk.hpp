// ParaView output: VTK XML PolyData (.vtp) per frame and one .pvd collection
// whose timesteps are the frames' physical times [s]. A writer of its own (the
// VTK library is far too big a dependency) writing what VTK's own writers
// write: version 1.0, header_type UInt64, every DataArray format="appended" in
// one <AppendedData encoding="raw"> section, each compressed by zlib in VTK's
// blocks (vtkZLibDataCompressor); Float32 for points and float arrays (the
// grains' velocity, angular_velocity and contact_force rounded further to 15
// significant bits; the time Float64), Int32 ids and cells, UInt8 contacts.
// About 38 bytes per grain per frame for a 3D bed (docs/figures.md).
//
// Per frame two pieces (parts of the collection):
//   part 0, grains_NNNNNN.vtp: one point per grain (all one poly-vertex cell), point
//     arrays radius [m], velocity [m/s], angular_velocity [rad/s], id,
//     contact_force [N] (sum of contact forces, gravity excluded) and
//     contacts (grains and walls touched, at most 255; 0 = in flight);
//   part 1, walls_NNNNNN.vtp: each wall's surface (a line segment in 2D,
//     quadrilaterals in 3D: a plane's rectangle, a cylinder's 48 faces),
//     written every frame (the plate moves), cell array wall_id, clipped to
//     a box fixed at the first frame.
// Every file carries the time as field data TimeValue [s]. In ParaView: open
// the .pvd, apply Glyph (Sphere, scale by radius, scale factor 2) to part 0.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "shakedem/base/checkpoint.hpp"
#include "shakedem/observe/fields.hpp"
#include "shakedem/observe/frame.hpp"

namespace shakedem {

// The grains of one frame as a .vtp document.
std::string vtp_grains(const Frame& f);
// The walls of one frame clipped to `box`, each its shape's surface
// (geometry/walls/): line segments in 2D, quadrilaterals in 3D, as a .vtp document.
std::string vtp_walls(const Frame& f, const Bounds& box);
// A box around the grains of `f` and the bounded walls, with a margin of
// `margin` [m] and room above the grains of `headroom` [m] (along the
// vertical axis; 2D: z = 0).
Bounds frame_box(const Frame& f, double margin, double headroom);

// Coarse-grained fields (observe/fields.hpp) as VTK XML ImageData (.vti,
// binary as the .vtp files: appended raw, zlib-compressed; Float32 arrays)
// on the section plane (ParaView's x: the box's x, y: the height above the
// floor): point data density [kg/m^2 in 2D, kg/m^3 in 3D], solid_fraction [-]
// (density times area_per_mass), velocity [m/s] (x and vertical components;
// 0 where no mass came), temperature [m^2/s^2], and where the stress was
// sampled stress_xx, stress_zz, stress_xz and pressure (their mean normal
// part, (xx + zz) / 2) [N/m in 2D, Pa in 3D; compressive positive]; field
// data TimeValue [s]. The rows end one above the last one holding mass.
std::string vti_fields(const Fields& f, double area_per_mass, double time_s);

struct PvdEntry {
  double time_s;
  int part;
  std::string file;  // relative to the .pvd
};
std::string pvd_collection(const std::vector<PvdEntry>& entries);

// Writes DIR/NAME.pvd and DIR/NAME/{grains,walls}_NNNNNN.vtp. add() writes a
// frame's files at once; finish() writes the .pvd (also after an interrupt).
class VtkSeries {
 public:
  VtkSeries(std::filesystem::path dir, std::string name);
  void add(const Frame& f);
  void finish();
  int frames() const { return frames_; }
  // The series so far, for a checkpoint (records vtk.*), and back: a resumed
  // run adds its frames after these, with the same numbering and box.
  void save(CheckpointWriter& w) const;
  void restore(const CheckpointReader& r);
  std::filesystem::path pvd_path() const { return dir_ / (name_ + ".pvd"); }

 private:
  std::filesystem::path dir_;
  std::string name_;
  int frames_ = 0;
  bool have_box_ = false;
  Bounds box_{};
  std::vector<PvdEntry> entries_;
};

}  // namespace shakedem
