#include "shakedem/io/vtk.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <iterator>

#include <fmt/format.h>

#include "shakedem/base/atomic_file.hpp"

namespace shakedem {

namespace {

void header(std::string& out) {
  out += "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "  <PolyData>\n";
}
void footer(std::string& out) { out += "  </PolyData>\n</VTKFile>\n"; }

void time_field(std::string& out, double t) {
  fmt::format_to(std::back_inserter(out),
                 "    <FieldData>\n"
                 "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">{:.12g}"
                 "</DataArray>\n"
                 "    </FieldData>\n",
                 t);
}

std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.12g}", v) : "0"; }

void vectors(std::string& out, const char* name, const std::vector<Vec3>& v) {
  fmt::format_to(std::back_inserter(out),
                 "        <DataArray type=\"Float64\" Name=\"{}\" NumberOfComponents=\"3\" format=\"ascii\">\n", name);
  for (const Vec3& a : v) fmt::format_to(std::back_inserter(out), "          {} {} {}\n", num(a[0]), num(a[1]), num(a[2]));
  out += "        </DataArray>\n";
}

template <class T>
void scalars(std::string& out, const char* type, const char* name, const std::vector<T>& v) {
  fmt::format_to(std::back_inserter(out), "        <DataArray type=\"{}\" Name=\"{}\" format=\"ascii\">\n         ",
                 type, name);
  for (const T& a : v) {
    if constexpr (std::is_floating_point_v<T>) out += ' ', out += num(a);
    else fmt::format_to(std::back_inserter(out), " {}", a);
  }
  out += "\n        </DataArray>\n";
}

// Cells of `count` single points (verts) or point pairs (lines): connectivity and offsets.
void cells(std::string& out, const char* tag, std::size_t count, std::size_t per_cell) {
  fmt::format_to(std::back_inserter(out), "      <{}>\n", tag);
  out += "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n         ";
  for (std::size_t k = 0; k < count * per_cell; ++k) fmt::format_to(std::back_inserter(out), " {}", k);
  out += "\n        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n         ";
  for (std::size_t k = 1; k <= count; ++k) fmt::format_to(std::back_inserter(out), " {}", k * per_cell);
  fmt::format_to(std::back_inserter(out), "\n        </DataArray>\n      </{}>\n", tag);
}

// The part of the line n . x = level inside the box (2D), or false if it misses it.
bool clip_line(const FrameWall& w, const Box2& b, Vec3& p, Vec3& q) {
  const double nx = w.normal[0], ny = w.normal[1];
  const double cx = nx * w.level_m, cy = ny * w.level_m;  // the point of the line nearest the origin
  const double tx = -ny, ty = nx;                         // along the line
  double s0 = -INFINITY, s1 = INFINITY;
  auto slab = [&](double c, double t, double lo, double hi) {
    if (std::abs(t) < 1e-15) return c >= lo && c <= hi;
    double a = (lo - c) / t, z = (hi - c) / t;
    if (a > z) std::swap(a, z);
    s0 = std::max(s0, a), s1 = std::min(s1, z);
    return s0 <= s1;
  };
  if (!slab(cx, tx, b.x0, b.x1) || !slab(cy, ty, b.y0, b.y1)) return false;
  p = {cx + s0 * tx, cy + s0 * ty, 0.0};
  q = {cx + s1 * tx, cy + s1 * ty, 0.0};
  return true;
}

}  // namespace

std::string vtp_grains(const Frame& f) {
  std::string out;
  header(out);
  time_field(out, f.time_s);
  const std::size_t n = f.size();
  fmt::format_to(std::back_inserter(out),
                 "    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" "
                 "NumberOfPolys=\"0\">\n",
                 n, n);
  out += "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
  scalars(out, "Float64", "radius", f.radius);
  vectors(out, "velocity", f.velocity);
  vectors(out, "angular_velocity", f.angular_velocity);
  std::vector<std::int64_t> ids(n);
  for (std::size_t i = 0; i < n; ++i) ids[i] = static_cast<std::int64_t>(i);
  scalars(out, "Int64", "id", ids);
  vectors(out, "contact_force", f.contact_force);
  scalars(out, "Int32", "contacts", f.contacts);
  out += "      </PointData>\n      <Points>\n";
  vectors(out, "position", f.position);
  out += "      </Points>\n";
  cells(out, "Verts", n, 1);
  out += "    </Piece>\n";
  footer(out);
  return out;
}

Box2 frame_box(const Frame& f, double margin, double headroom) {
  Box2 b{INFINITY, -INFINITY, INFINITY, -INFINITY};
  for (std::size_t i = 0; i < f.size(); ++i) {
    b.x0 = std::min(b.x0, f.position[i][0] - f.radius[i]), b.x1 = std::max(b.x1, f.position[i][0] + f.radius[i]);
    b.y0 = std::min(b.y0, f.position[i][1] - f.radius[i]), b.y1 = std::max(b.y1, f.position[i][1] + f.radius[i]);
  }
  for (const FrameWall& w : f.walls) {  // axis-aligned walls widen the box to include them
    if (std::abs(w.normal[0]) == 1.0) b.x0 = std::min(b.x0, w.normal[0] * w.level_m), b.x1 = std::max(b.x1, w.normal[0] * w.level_m);
    if (std::abs(w.normal[1]) == 1.0) b.y0 = std::min(b.y0, w.normal[1] * w.level_m), b.y1 = std::max(b.y1, w.normal[1] * w.level_m);
  }
  if (!(b.x0 <= b.x1)) b = {0, 0, 0, 0};
  return {b.x0 - margin, b.x1 + margin, b.y0 - margin, b.y1 + margin + headroom};
}

std::string vtp_walls(const Frame& f, const Box2& box) {
  std::vector<Vec3> points;
  std::vector<std::int32_t> ids;
  if (f.dimension == 2)
    for (std::size_t w = 0; w < f.walls.size(); ++w) {
      Vec3 p, q;
      if (!clip_line(f.walls[w], box, p, q)) continue;
      points.push_back(p), points.push_back(q);
      ids.push_back(static_cast<std::int32_t>(w));
    }
  std::string out;
  header(out);
  time_field(out, f.time_s);
  fmt::format_to(std::back_inserter(out),
                 "    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"{}\" NumberOfStrips=\"0\" "
                 "NumberOfPolys=\"0\">\n",
                 points.size(), ids.size());
  out += "      <CellData Scalars=\"wall_id\">\n";
  scalars(out, "Int32", "wall_id", ids);
  out += "      </CellData>\n      <Points>\n";
  vectors(out, "position", points);
  out += "      </Points>\n";
  cells(out, "Lines", ids.size(), 2);
  out += "    </Piece>\n";
  footer(out);
  return out;
}

std::string pvd_collection(const std::vector<PvdEntry>& entries) {
  std::string out =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  for (const PvdEntry& e : entries)
    fmt::format_to(std::back_inserter(out), "    <DataSet timestep=\"{:.12g}\" group=\"\" part=\"{}\" file=\"{}\"/>\n",
                   e.time_s, e.part, e.file);
  out += "  </Collection>\n</VTKFile>\n";
  return out;
}

VtkSeries::VtkSeries(std::filesystem::path dir, std::string name) : dir_(std::move(dir)), name_(std::move(name)) {
  make_output_dir(dir_ / name_, "--out");
}

void VtkSeries::add(const Frame& f) {
  if (!have_box_) {
    double r = 0;
    for (double ri : f.radius) r = std::max(r, ri);
    box_ = frame_box(f, r, 4.0 * r);
    have_box_ = true;
  }
  const std::string grains = fmt::format("{}/grains_{:06d}.vtp", name_, frames_);
  const std::string walls = fmt::format("{}/walls_{:06d}.vtp", name_, frames_);
  write_file_atomically(dir_ / grains, vtp_grains(f));
  write_file_atomically(dir_ / walls, vtp_walls(f, box_));
  entries_.push_back({f.time_s, 0, grains});
  entries_.push_back({f.time_s, 1, walls});
  ++frames_;
}

void VtkSeries::finish() { write_file_atomically(pvd_path(), pvd_collection(entries_)); }

}  // namespace shakedem
