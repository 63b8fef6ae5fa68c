#include "shakedem/io/vtk.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <stdexcept>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <string_view>
#include <iterator>
#include <limits>

#include <fmt/format.h>
#include <zlib.h>

#include "shakedem/base/atomic_file.hpp"

namespace shakedem {

namespace {

// Binary VTK XML (PolyData .vtp, ImageData .vti) as VTK's own writers write it (vtkXMLWriter, data
// mode "appended", raw encoding, vtkZLibDataCompressor, header type UInt64):
// each DataArray is format="appended" with the offset of its bytes in the one
// <AppendedData encoding="raw"> section, counted from the first byte after its
// '_'. An array's bytes are its values (little endian) cut into blocks of
// kBlockBytes, each compressed on its own by zlib, after a header of UInt64s:
// the number of blocks, the block size, the size of the last block if partial
// (0 if full), then each block's compressed size.
constexpr std::size_t kBlockBytes = 32768;  // vtkXMLWriter's default
constexpr int kZlibLevel = 9;               // any level reads back; 9 is the smallest

static_assert(std::endian::native == std::endian::little, "the .vtp files say byte_order=\"LittleEndian\"");

void put_u64(std::string& out, std::uint64_t v) {
  char b[8];
  std::memcpy(b, &v, 8);
  out.append(b, 8);
}

// `bytes` as VTK's compressed block format.
std::string zlib_blocks(const unsigned char* bytes, std::size_t size) {
  const std::size_t blocks = (size + kBlockBytes - 1) / kBlockBytes;
  std::string header, body;
  put_u64(header, blocks);
  put_u64(header, kBlockBytes);
  put_u64(header, size % kBlockBytes);
  std::vector<unsigned char> buf(compressBound(kBlockBytes));
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t len = std::min(kBlockBytes, size - b * kBlockBytes);
    uLongf out_len = static_cast<uLongf>(buf.size());
    if (compress2(buf.data(), &out_len, bytes + b * kBlockBytes, static_cast<uLong>(len), kZlibLevel) != Z_OK)
      throw std::runtime_error("zlib could not compress a ParaView frame");
    put_u64(header, out_len);
    body.append(reinterpret_cast<const char*>(buf.data()), out_len);
  }
  return header + body;
}

// Non-finite values become 0, as in the ASCII files before.
float float32(double v) {
  const float x = static_cast<float>(v);
  return std::isfinite(x) ? x : 0.0f;
}
std::vector<float> float32s(const std::vector<double>& v) {
  std::vector<float> out(v.size());
  std::transform(v.begin(), v.end(), out.begin(), float32);
  return out;
}
std::vector<float> float32s(const std::vector<Vec3>& v) {
  std::vector<float> out;
  out.reserve(3 * v.size());
  for (const Vec3& a : v)
    for (double c : a) out.push_back(float32(c));
  return out;
}

// Rounded (to nearest, on the magnitude) to kVectorBits significant bits of
// the Float32's 24: a relative error of at most 2^-kVectorBits (2.4e-4, four digits). The
// low byte of every value is then 0, which zlib stores in a fraction of a bit;
// random low bits would not compress at all. For velocity, angular_velocity
// and contact_force: what a picture, a colour map or a glyph needs, and the
// files about 10 bytes per grain smaller in 3D (docs/figures.md); 24 keeps
// the Float32 whole.
constexpr int kVectorBits = 12;
std::vector<float> rounded(std::vector<float> v) {
  constexpr std::uint32_t drop = 24 - kVectorBits, half = 1u << (drop - 1), mask = ~((1u << drop) - 1);
  for (float& x : v) {
    const std::uint32_t bits = std::bit_cast<std::uint32_t>(x);
    const float r = std::bit_cast<float>((bits + half) & mask);
    if (std::isfinite(r)) x = r;  // finite in: the carry may only reach the next power of 2
  }
  return v;
}

// One binary document (.vtp, .vti): the markup so far (`xml`) and the appended section.
struct AppendedDoc {
  std::string type;  // PolyData, ImageData
  std::string xml;
  std::string appended;

  // `attributes`: those of the <PolyData ...> or <ImageData ...> element.
  explicit AppendedDoc(std::string type_name, std::string_view attributes = "") : type(std::move(type_name)) {
    xml = "<?xml version=\"1.0\"?>\n<VTKFile type=\"";
    xml += type;
    xml += "\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\" "
           "compressor=\"vtkZLibDataCompressor\">\n  <";
    xml += type;
    if (!attributes.empty()) xml += ' ', xml += attributes;
    xml += ">\n";
  }

  // An array of `components` per tuple; its offset (for same()).
  template <class T>
  std::size_t array(const char* type_name, const char* name, int components, const std::vector<T>& v) {
    const std::size_t offset = appended.size();
    same(type_name, name, components, offset);
    appended += zlib_blocks(reinterpret_cast<const unsigned char*>(v.data()), v.size() * sizeof(T));
    return offset;
  }
  // An array whose values are those of the array at `offset` (written once:
  // VTK's reader reads each array from its offset).
  void same(const char* type_name, const char* name, int components, std::size_t offset) {
    fmt::format_to(std::back_inserter(xml), "        <DataArray type=\"{}\" Name=\"{}\" ", type_name, name);
    if (components != 1) fmt::format_to(std::back_inserter(xml), "NumberOfComponents=\"{}\" ", components);
    fmt::format_to(std::back_inserter(xml), "format=\"appended\" offset=\"{}\"/>\n", offset);
  }
  void time(double t) {
    xml += "    <FieldData>\n";
    fmt::format_to(std::back_inserter(xml),
                   "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"appended\" "
                   "offset=\"{}\"/>\n",
                   appended.size());
    const double v = t;
    appended += zlib_blocks(reinterpret_cast<const unsigned char*>(&v), sizeof v);
    xml += "    </FieldData>\n";
  }
  std::string finish() {
    xml += "  </";
    xml += type;
    xml += ">\n  <AppendedData encoding=\"raw\">\n   _";
    xml += appended;
    xml += "\n  </AppendedData>\n</VTKFile>\n";
    return std::move(xml);
  }
};

// An attribute value (ImageData's origin and spacing): 12 digits, non-finite 0.
std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.12g}", v) : "0"; }

}  // namespace

std::string vti_fields(const Fields& f, double area_per_mass, double time_s) {
  const FieldGrid& g = f.grid;
  std::size_t rows = 1;
  for (std::size_t iz = 0; iz < g.nz; ++iz)
    for (std::size_t ix = 0; ix < g.nx; ++ix)
      if (f.rho[iz * g.nx + ix] > 0) rows = std::min(g.nz, iz + 2);
  const std::size_t n = rows * g.nx;
  AppendedDoc doc("ImageData", fmt::format("WholeExtent=\"0 {0} 0 {1} 0 0\" Origin=\"{2} 0 0\" Spacing=\"{3} {3} {3}\"",
                                           g.nx - 1, rows - 1, num(g.x0), num(g.h)));
  doc.time(time_s);
  fmt::format_to(std::back_inserter(doc.xml), "    <Piece Extent=\"0 {} 0 {} 0 0\">\n", g.nx - 1, rows - 1);
  doc.xml += "      <PointData Scalars=\"solid_fraction\" Vectors=\"velocity\">\n";
  // Float32: a coarse-grained field's own noise is far above its 6e-8 relative rounding.
  const auto finite = [](const std::vector<double>& v, std::size_t k) {
    return k < v.size() && std::isfinite(v[k]) ? v[k] : 0.0;
  };
  std::vector<float> rho(n), phi(n), temp(n), vel(3 * n);
  for (std::size_t k = 0; k < n; ++k) {
    rho[k] = float32(f.rho[k]);
    phi[k] = float32(f.rho[k] * area_per_mass);
    temp[k] = float32(finite(f.temperature, k));
    vel[3 * k] = float32(finite(f.vx, k)), vel[3 * k + 1] = float32(finite(f.vz, k)), vel[3 * k + 2] = 0.0f;
  }
  doc.array("Float32", "density", 1, rho);
  doc.array("Float32", "solid_fraction", 1, phi);
  doc.array("Float32", "velocity", 3, vel);
  doc.array("Float32", "temperature", 1, temp);
  // The stress, in the section's axes (x, z as the image's x, y); its mean normal part.
  const bool stress = !f.stress_zz.empty() && std::any_of(f.stress_zz.begin(), f.stress_zz.end(),
                                                          [](double v) { return std::isfinite(v); });
  if (stress) {
    std::vector<float> xx(n), zz(n), xz(n), p(n);
    for (std::size_t k = 0; k < n; ++k) {
      const double sxx = finite(f.stress_xx, k), szz = finite(f.stress_zz, k);
      xx[k] = float32(sxx), zz[k] = float32(szz), xz[k] = float32(finite(f.stress_xz, k));
      p[k] = float32(0.5 * (sxx + szz));
    }
    doc.array("Float32", "stress_xx", 1, xx);
    doc.array("Float32", "stress_zz", 1, zz);
    doc.array("Float32", "stress_xz", 1, xz);
    doc.array("Float32", "pressure", 1, p);
  }
  doc.xml += "      </PointData>\n    </Piece>\n";
  return doc.finish();
}

std::string vtp_grains(const Frame& f) {
  const std::size_t n = f.size();
  AppendedDoc doc("PolyData");
  doc.time(f.time_s);
  // The grains as one cell, a poly-vertex of all points (ParaView draws it as
  // points; Glyph takes the points): its connectivity is the ids, written once.
  const std::size_t verts = n > 0 ? 1 : 0;
  fmt::format_to(std::back_inserter(doc.xml),
                 "    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" "
                 "NumberOfPolys=\"0\">\n",
                 n, verts);
  doc.xml += "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
  doc.array("Float32", "radius", 1, float32s(f.radius));
  doc.array("Float32", "velocity", 3, rounded(float32s(f.velocity)));
  doc.array("Float32", "angular_velocity", 3, rounded(float32s(f.angular_velocity)));
  std::vector<std::int32_t> ids(n);
  for (std::size_t i = 0; i < n; ++i) ids[i] = static_cast<std::int32_t>(i);
  const std::size_t ids_at = doc.array("Int32", "id", 1, ids);
  doc.array("Float32", "contact_force", 3, rounded(float32s(f.contact_force)));
  std::vector<std::uint8_t> contacts(n);
  for (std::size_t i = 0; i < n; ++i) contacts[i] = static_cast<std::uint8_t>(std::clamp(f.contacts[i], 0, 255));
  doc.array("UInt8", "contacts", 1, contacts);
  doc.xml += "      </PointData>\n      <Points>\n";
  doc.array("Float32", "position", 3, float32s(f.position));
  doc.xml += "      </Points>\n      <Verts>\n";
  doc.same("Int32", "connectivity", 1, ids_at);
  doc.array("Int32", "offsets", 1, std::vector<std::int32_t>(verts, static_cast<std::int32_t>(n)));
  doc.xml += "      </Verts>\n    </Piece>\n";
  return doc.finish();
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
  AppendedDoc doc("PolyData");
  doc.time(f.time_s);
  fmt::format_to(std::back_inserter(doc.xml),
                 "    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"{}\" NumberOfStrips=\"0\" "
                 "NumberOfPolys=\"{}\">\n",
                 mesh.points.size(), lines ? ids.size() : 0, lines ? 0 : ids.size());
  doc.xml += "      <CellData Scalars=\"wall_id\">\n";
  doc.array("Int32", "wall_id", 1, ids);
  doc.xml += "      </CellData>\n      <Points>\n";
  doc.array("Float32", "position", 3, float32s(mesh.points));
  doc.xml += "      </Points>\n";
  fmt::format_to(std::back_inserter(doc.xml), "      <{}>\n", lines ? "Lines" : "Polys");
  std::vector<std::int32_t> connectivity, offsets;
  for (const auto& c : mesh.cells) {
    for (int k : c) connectivity.push_back(static_cast<std::int32_t>(k));
    offsets.push_back(static_cast<std::int32_t>(connectivity.size()));
  }
  doc.array("Int32", "connectivity", 1, connectivity);
  doc.array("Int32", "offsets", 1, offsets);
  fmt::format_to(std::back_inserter(doc.xml), "      </{}>\n    </Piece>\n", lines ? "Lines" : "Polys");
  return doc.finish();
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
