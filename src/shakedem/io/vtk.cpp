#include "shakedem/io/vtk.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <iterator>
#include <limits>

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

// Cells of `count` single points (verts): connectivity and offsets.
void cells(std::string& out, const char* tag, std::size_t count, std::size_t per_cell) {
  fmt::format_to(std::back_inserter(out), "      <{}>\n", tag);
  out += "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n         ";
  for (std::size_t k = 0; k < count * per_cell; ++k) fmt::format_to(std::back_inserter(out), " {}", k);
  out += "\n        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n         ";
  for (std::size_t k = 1; k <= count; ++k) fmt::format_to(std::back_inserter(out), " {}", k * per_cell);
  fmt::format_to(std::back_inserter(out), "\n        </DataArray>\n      </{}>\n", tag);
}

}  // namespace

std::string vti_fields(const Fields& f, double area_per_mass, double time_s) {
  const FieldGrid& g = f.grid;
  std::size_t rows = 1;
  for (std::size_t iz = 0; iz < g.nz; ++iz)
    for (std::size_t ix = 0; ix < g.nx; ++ix)
      if (f.rho[iz * g.nx + ix] > 0) rows = std::min(g.nz, iz + 2);
  const std::size_t n = rows * g.nx;
  std::string out = "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"0.1\" byte_order=\"LittleEndian\">\n";
  fmt::format_to(std::back_inserter(out),
                 "  <ImageData WholeExtent=\"0 {0} 0 {1} 0 0\" Origin=\"{2} 0 0\" Spacing=\"{3} {3} {3}\">\n",
                 g.nx - 1, rows - 1, num(g.x0), num(g.h));
  time_field(out, time_s);
  fmt::format_to(std::back_inserter(out), "    <Piece Extent=\"0 {} 0 {} 0 0\">\n", g.nx - 1, rows - 1);
  out += "      <PointData Scalars=\"solid_fraction\" Vectors=\"velocity\">\n";
  std::vector<double> rho(f.rho.begin(), f.rho.begin() + static_cast<std::ptrdiff_t>(n)), phi(n), temp(n);
  std::vector<Vec3> vel(n);
  const auto finite = [](const std::vector<double>& v, std::size_t k) {
    return k < v.size() && std::isfinite(v[k]) ? v[k] : 0.0;
  };
  for (std::size_t k = 0; k < n; ++k) {
    phi[k] = rho[k] * area_per_mass;
    temp[k] = finite(f.temperature, k);
    vel[k] = {finite(f.vx, k), finite(f.vz, k), 0.0};
  }
  scalars(out, "Float64", "density", rho);
  scalars(out, "Float64", "solid_fraction", phi);
  vectors(out, "velocity", vel);
  scalars(out, "Float64", "temperature", temp);
  // The stress, in the section's axes (x, z as the image's x, y); its mean normal part.
  const bool stress = !f.stress_zz.empty() && std::any_of(f.stress_zz.begin(), f.stress_zz.end(),
                                                          [](double v) { return std::isfinite(v); });
  if (stress) {
    std::vector<double> xx(n), zz(n), xz(n), p(n);
    for (std::size_t k = 0; k < n; ++k) {
      xx[k] = finite(f.stress_xx, k), zz[k] = finite(f.stress_zz, k), xz[k] = finite(f.stress_xz, k);
      p[k] = 0.5 * (xx[k] + zz[k]);
    }
    scalars(out, "Float64", "stress_xx", xx);
    scalars(out, "Float64", "stress_zz", zz);
    scalars(out, "Float64", "stress_xz", xz);
    scalars(out, "Float64", "pressure", p);
  }
  out += "      </PointData>\n    </Piece>\n  </ImageData>\n</VTKFile>\n";
  return out;
}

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

Bounds frame_box(const Frame& f, double margin, double headroom) {
  const std::size_t dim = f.dimension == 3 ? 3 : 2;
  Bounds b;
  for (std::size_t d = 0; d < 3; ++d) b.lo[d] = INFINITY, b.hi[d] = -INFINITY;
  for (std::size_t i = 0; i < f.size(); ++i)
    for (std::size_t d = 0; d < dim; ++d) {
      b.lo[d] = std::min(b.lo[d], f.position[i][d] - f.radius[i]);
      b.hi[d] = std::max(b.hi[d], f.position[i][d] + f.radius[i]);
    }
  for (const FrameWall& w : f.walls)  // bounded walls widen the box to hold them
    std::visit([&](const auto& sh) { sh.widen(w.displacement_m, b); }, w.shape);
  if (!(b.lo[0] <= b.hi[0])) b = Bounds{};
  for (std::size_t d = 0; d < 3; ++d) {
    if (d >= dim) {
      b.lo[d] = b.hi[d] = 0.0;
      continue;
    }
    b.lo[d] -= margin;
    b.hi[d] += margin + (d == dim - 1 ? headroom : 0.0);
  }
  return b;
}

std::string vtp_walls(const Frame& f, const Bounds& box) {
  WallMesh mesh;
  std::vector<std::int32_t> ids;
  for (std::size_t w = 0; w < f.walls.size(); ++w) {
    const std::size_t before = mesh.cells.size();
    std::visit([&](const auto& sh) { sh.surface(f.walls[w].displacement_m, box, f.dimension, mesh); },
               f.walls[w].shape);
    ids.insert(ids.end(), mesh.cells.size() - before, static_cast<std::int32_t>(w));
  }
  const bool lines = f.dimension != 3;
  std::string out;
  header(out);
  time_field(out, f.time_s);
  fmt::format_to(std::back_inserter(out),
                 "    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"{}\" NumberOfStrips=\"0\" "
                 "NumberOfPolys=\"{}\">\n",
                 mesh.points.size(), lines ? ids.size() : 0, lines ? 0 : ids.size());
  out += "      <CellData Scalars=\"wall_id\">\n";
  scalars(out, "Int32", "wall_id", ids);
  out += "      </CellData>\n      <Points>\n";
  vectors(out, "position", mesh.points);
  out += "      </Points>\n";
  fmt::format_to(std::back_inserter(out), "      <{}>\n", lines ? "Lines" : "Polys");
  out += "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n         ";
  for (const auto& c : mesh.cells)
    for (int k : c) fmt::format_to(std::back_inserter(out), " {}", k);
  out += "\n        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n         ";
  std::size_t end = 0;
  for (const auto& c : mesh.cells) fmt::format_to(std::back_inserter(out), " {}", end += c.size());
  fmt::format_to(std::back_inserter(out), "\n        </DataArray>\n      </{}>\n", lines ? "Lines" : "Polys");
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
  make_subfolder(dir_, name_, "--out");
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

void VtkSeries::save(CheckpointWriter& w) const {
  w.put_int("vtk.frames", frames_);
  w.put_int("vtk.have_box", have_box_);
  w.put("vtk.box_m", std::vector<double>{box_.lo[0], box_.lo[1], box_.lo[2], box_.hi[0], box_.hi[1], box_.hi[2]});
  std::vector<double> times;
  std::vector<std::int64_t> parts;
  std::string files;
  for (const PvdEntry& e : entries_) {
    times.push_back(e.time_s);
    parts.push_back(e.part);
    files += e.file;
    files += '\n';
  }
  w.put("vtk.time_s", times);
  w.put_int("vtk.part", parts);
  w.put_text("vtk.file", files);
}

void VtkSeries::restore(const CheckpointReader& r) {
  const std::int64_t frames = r.i64("vtk.frames");
  if (frames < 0 || frames > std::numeric_limits<int>::max() / 2) r.fail("record vtk.frames is out of range");
  frames_ = static_cast<int>(frames);
  have_box_ = r.i64("vtk.have_box") != 0;
  const std::vector<double> b = r.f64s("vtk.box_m", 6);
  box_ = {{b[0], b[1], b[2]}, {b[3], b[4], b[5]}};
  const std::vector<double> times = r.f64s("vtk.time_s");
  const std::vector<std::int64_t> parts = r.i64s("vtk.part", times.size());
  const std::string files = r.text("vtk.file");
  entries_.clear();
  std::size_t at = 0;
  for (std::size_t k = 0; k < times.size(); ++k) {
    const std::size_t end = files.find('\n', at);
    if (end == std::string::npos) r.fail("record vtk.file has fewer names than vtk.time_s has times");
    // What add() names: NAME/grains_NNNNNN.vtp, part 0 or 1 (the .pvd links
    // them, so nothing else: no markup, no other folder).
    const std::string file = files.substr(at, end - at);
    const std::string base = file.substr(std::min(file.size(), name_.size() + 1));
    const bool plain = file.starts_with(name_ + "/") && base.ends_with(".vtp") && base.front() != '.' &&
                       std::all_of(base.begin(), base.end(), [](char c) {
                         return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
                       });
    if (!plain) r.fail(fmt::format("record vtk.file: \"{}\" is not a file of {}/", escaped(file), name_));
    if (parts[k] != 0 && parts[k] != 1) r.fail("record vtk.part holds a part other than 0 and 1");
    entries_.push_back({times[k], static_cast<int>(parts[k]), file});
    at = end + 1;
  }
  if (entries_.size() != 2 * static_cast<std::size_t>(frames_))  // frames_ >= 0: checked above
    r.fail("records vtk.frames and vtk.time_s disagree");
  // The frames written before the checkpoint are the series' first part: one missing
  // would leave a .pvd that names it.
  for (const PvdEntry& e : entries_) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(std::filesystem::symlink_status(dir_ / e.file, ec)))
      throw ParameterError(fmt::format("--resume = {}: {}, a ParaView frame written before the checkpoint, is missing "
                                       "(or not a file); restore it, or start a new run with --out",
                                       escaped(dir_.string()), escaped(e.file)));
  }
}

void VtkSeries::finish() { write_file_atomically(pvd_path(), pvd_collection(entries_)); }

}  // namespace shakedem
