// The ParaView files read back by VTK itself: a short column and a short bed
// run with --vtk, then /usr/bin/python3 with python3-vtk9 (the Makefile's
// APT_PACKAGES installs it) reads a frame with vtkXMLPolyDataReader and the
// .pvd as XML, each file it names read by VTK too: the number of points
// is the grains', a position and the radius equal the frame's values (frames.csv,
// the known radius) to Float32 precision, and the .pvd lists every frame.
// Without python3-vtk9 the tests fail, saying so: they do not skip.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "cli_test_support.hpp"

namespace {

using cli_test::run;
using cli_test::ScratchDir;
namespace fs = std::filesystem;

// Runs /usr/bin/python3 on `script` with `args`; its stdout, or "" with the
// reason in *why if it failed.
std::string python(const ScratchDir& d, const std::string& script, const std::vector<std::string>& args,
                   std::string* why) {
  cli_test::write_file(d / "read.py", script);
  std::string cmd = "/usr/bin/python3 '" + (d / "read.py").string() + "'";
  for (const std::string& a : args) cmd += " '" + a + "'";
  cmd += " >'" + (d / "py.out").string() + "' 2>'" + (d / "py.err").string() + "'";
  const int code = std::system(cmd.c_str());
  if (code != 0) {
    *why = "python3 exited with " + std::to_string(code) + ": " + cli_test::read_file(d / "py.err");
    return "";
  }
  return cli_test::read_file(d / "py.out");
}

// python3-vtk9 importable, or a failure that says how to get it.
void require_vtk(const ScratchDir& d) {
  std::string why;
  const std::string v = python(d, "import vtk\nprint(vtk.vtkVersion.GetVTKVersion())\n", {}, &why);
  ASSERT_FALSE(v.empty()) << "python3-vtk9 is missing (/usr/bin/python3 cannot import vtk): install it with "
                             "`apt-get install -y python3-vtk9` (`make deps` does). "
                          << why;
}

// Reads FILE.vtp with VTK's XML reader: the number of points, then per point
// (id order) x y z radius, one line each; then the arrays' names and types.
// A Python script that opens argv[1] with VTK's `reader` (exit 1 on a reader error), then `body`.
std::string reader_script(const std::string& reader, const std::string& body) {
  return "import sys, vtk\nr = vtk." + reader +
         "()\nr.SetFileName(sys.argv[1])\nr.Update()\nif r.GetErrorCode() != 0:\n    sys.exit(\"reader error %d\" % "
         "r.GetErrorCode())\n" +
         body;
}

const std::string kReadVtp = reader_script("vtkXMLPolyDataReader", R"(p = r.GetOutput()
pd = p.GetPointData()
print(p.GetNumberOfPoints(), p.GetNumberOfVerts())
pts, rad = p.GetPoints(), pd.GetArray("radius")
for i in range(p.GetNumberOfPoints()):
    x = pts.GetPoint(i)
    print(repr(x[0]), repr(x[1]), repr(x[2]), repr(rad.GetValue(i)))
for k in range(pd.GetNumberOfArrays()):
    a = pd.GetArray(k)
    print("array", a.GetName(), a.GetDataTypeAsString().replace(" ", "_"), a.GetNumberOfComponents())
print("time", repr(p.GetFieldData().GetArray("TimeValue").GetValue(0)))
)");

// Reads the .pvd as ParaView does (vtkXMLCollectionReader is ParaView's; the
// collection is plain XML): the number of datasets, then each timestep and file,
// each file opened by VTK's reader.
const char* kReadPvd = R"(import sys, os, vtk
import xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
sets = root.find("Collection").findall("DataSet")
print(len(sets))
for s in sets:
    f = os.path.join(os.path.dirname(sys.argv[1]), s.get("file"))
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(f)
    r.Update()
    print(s.get("timestep"), s.get("part"), s.get("file"), r.GetErrorCode(), r.GetOutput().GetNumberOfPoints())
)";

struct Point {
  double x, y, z, r;
};
struct VtpRead {
  long points = -1, verts = -1;
  std::vector<Point> p;
  std::vector<std::string> arrays;  // "name type components"
  double time = NAN;
};

VtpRead read_vtp(const ScratchDir& d, const fs::path& file) {
  std::string why;
  const std::string out = python(d, kReadVtp, {file.string()}, &why);
  EXPECT_FALSE(out.empty()) << why;
  VtpRead v;
  std::istringstream in(out);
  in >> v.points >> v.verts;
  for (long i = 0; i < v.points; ++i) {
    Point q{};
    in >> q.x >> q.y >> q.z >> q.r;
    v.p.push_back(q);
  }
  for (std::string word; in >> word;) {
    if (word == "array") {
      std::string name, type, comps;
      in >> name >> type >> comps;
      v.arrays.push_back(name + " " + type + " " + comps);
    } else if (word == "time") {
      in >> v.time;
    }
  }
  return v;
}

// |a - b| within Float32 rounding of b (and b's own printed digits).
bool float32_equal(double a, double b) { return std::abs(a - b) <= 1.2e-7 * std::abs(b) + 1e-15; }

TEST(CliParaview, ColumnFramesReadBackWithVtk) {
  ScratchDir d;
  require_vtk(d);
  if (HasFatalFailure()) return;
  const fs::path out = d / "out";
  const auto r = run({"run", "--balls", "5", "--amplitude", "2e-3", "--frequency", "20", "--duration", "0.1",
                      "--snapshots", "0", "--vtk", "--no-figures", "--out", out.string()},
                     d.path());
  ASSERT_EQ(r.code, 0) << r.err;
  // The default interval: 20 frames per period of 20 Hz, 2.5 ms; t = 0 to 0.1 s: 41 frames.
  EXPECT_NE(r.out.find("41 ParaView frames"), std::string::npos) << r.out;
  const VtpRead v = read_vtp(d, out / "column" / "grains_000000.vtp");
  ASSERT_EQ(v.points, 5);
  EXPECT_EQ(v.verts, 1);  // one poly-vertex of all grains
  EXPECT_EQ(v.time, 0.0);
  // frames.csv at t = 0: frame,time_s,id,x_m,y_m,radius_m,...
  const auto rows = cli_test::lines_of(cli_test::read_file(out / "frames.csv"));
  ASSERT_EQ(rows.size(), 1u + 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    const auto c = cli_test::split(rows[1 + i], ',');
    ASSERT_GE(c.size(), 6u);
    const double x = std::stod(c[3]), y = std::stod(c[4]), rad = std::stod(c[5]);
    SCOPED_TRACE(i);
    EXPECT_TRUE(float32_equal(v.p[i].x, x)) << v.p[i].x << " vs " << x;
    EXPECT_TRUE(float32_equal(v.p[i].y, y)) << v.p[i].y << " vs " << y;
    EXPECT_EQ(v.p[i].z, 0.0);
    EXPECT_TRUE(float32_equal(v.p[i].r, rad)) << v.p[i].r << " vs " << rad;
    EXPECT_TRUE(float32_equal(v.p[i].r, 12.5e-3)) << v.p[i].r;
  }
  const std::vector<std::string> want = {"radius float 1",        "velocity float 3",       "angular_velocity float 3",
                                         "id int 1",              "contact_force float 3",  "contacts unsigned_char 1"};
  EXPECT_EQ(v.arrays, want);
  // The .pvd: every frame, grains and walls, in time order, each file read without error.
  std::string why;
  const std::string pvd = python(d, kReadPvd, {(out / "column.pvd").string()}, &why);
  ASSERT_FALSE(pvd.empty()) << why;
  const auto lines = cli_test::lines_of(pvd);
  ASSERT_EQ(lines.size(), 1u + 2u * 41u) << pvd;
  EXPECT_EQ(lines[0], "82");
  for (int k = 0; k < 41; ++k) {
    const auto g = cli_test::split(lines[1 + 2 * k], ' '), w = cli_test::split(lines[2 + 2 * k], ' ');
    ASSERT_EQ(g.size(), 5u);
    ASSERT_EQ(w.size(), 5u);
    SCOPED_TRACE(k);
    EXPECT_NEAR(std::stod(g[0]), 0.0025 * k, 1e-9);
    EXPECT_EQ(g[1], "0");
    EXPECT_EQ(g[2], fmt::format("column/grains_{:06d}.vtp", k));
    EXPECT_EQ(g[3], "0");  // no reader error
    EXPECT_EQ(g[4], "5");
    EXPECT_EQ(w[1], "1");
    EXPECT_EQ(w[2], fmt::format("column/walls_{:06d}.vtp", k));
    EXPECT_EQ(w[3], "0");
  }
}

TEST(CliParaview, BedFramesReadBackWithVtk) {
  ScratchDir d;
  require_vtk(d);
  if (HasFatalFailure()) return;
  const fs::path out = d / "out";
  const auto r = run({"run", "--scenario", "bed", "--dimension", "3", "--grains", "40", "--width", "0.04",
                      "--frequency", "25", "--amplitude", "1e-3", "--duration", "0.04", "--vtk", "--no-figures",
                      "--cache-dir", (d / "cache").string(), "--out", out.string()},
                     d.path());
  ASSERT_EQ(r.code, 0) << r.err;
  // 20 frames per period of 25 Hz: every 2 ms, t = 0 to 0.04 s.
  const auto last = out / "bed" / "grains_000020.vtp";
  EXPECT_TRUE(fs::exists(last));
  EXPECT_FALSE(fs::exists(out / "bed" / "grains_000021.vtp"));
  const VtpRead v = read_vtp(d, last);
  ASSERT_EQ(v.points, 40);
  EXPECT_NEAR(v.time, 0.04, 1e-9);
  for (const Point& q : v.p) {
    EXPECT_EQ(q.r, static_cast<double>(static_cast<float>(0.005)));  // the default radius, monodisperse
    EXPECT_TRUE(std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z));
    EXPECT_GT(q.z, 0.0);  // above the plate
  }
  std::string why;
  const std::string pvd = python(d, kReadPvd, {(out / "bed.pvd").string()}, &why);
  ASSERT_FALSE(pvd.empty()) << why;
  const auto lines = cli_test::lines_of(pvd);
  ASSERT_EQ(lines.size(), 1u + 2u * 21u) << pvd;
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const auto c = cli_test::split(lines[k], ' ');
    ASSERT_EQ(c.size(), 5u);
    EXPECT_EQ(c[3], "0") << lines[k];
  }
}

// Reads FILE.vti with VTK's XML reader: its dimensions and spacing, the sum of
// density (its mass per unit depth, times the node area), then the arrays'
// names, types and tuples, and the time.
const std::string kReadVti = reader_script("vtkXMLImageDataReader", R"(im = r.GetOutput()
d, h = im.GetDimensions(), im.GetSpacing()
pd = im.GetPointData()
rho = pd.GetArray("density")
print(d[0], d[1], d[2], repr(h[0]), repr(sum(rho.GetValue(i) for i in range(rho.GetNumberOfTuples()))))
for k in range(pd.GetNumberOfArrays()):
    a = pd.GetArray(k)
    print("array", a.GetName(), a.GetDataTypeAsString().replace(" ", "_"), a.GetNumberOfTuples())
print("time", repr(im.GetFieldData().GetArray("TimeValue").GetValue(0)))
)");

// The states command's fields: binary ImageData (appended raw, zlib, Float32)
// that VTK reads back, with the grains' mass on the grid.
TEST(CliParaview, StatesFieldsReadBackWithVtk) {
  ScratchDir d;
  require_vtk(d);
  if (HasFatalFailure()) return;
  const fs::path out = d / "st";
  const auto printed = run({"scenario", "bed"}, d.path());
  ASSERT_EQ(printed.code, 0) << printed.err;
  std::string toml;
  for (const std::string& line : cli_test::lines_of(printed.out))
    toml += (line.starts_with("grains = ") ? std::string("grains = 30") : line) + "\n";
  cli_test::write_file(d / "bed.toml", toml);
  const auto r = run({"states", (d / "bed.toml").string(), "--gamma", "2", "--frequency", "25",
                      "--ramp-periods", "2", "--transient-periods", "4", "--observe-periods", "8", "--no-figures",
                      "--cache-dir", (d / "cache").string(), "--out", out.string()},
                     d.path());
  ASSERT_EQ(r.code, 0) << r.err;
  const fs::path vti = out / "fields" / "gamma_2_grains_30_f_25.vti";
  ASSERT_TRUE(fs::exists(vti)) << r.out;
  const std::string doc = cli_test::read_file(vti);
  EXPECT_NE(doc.find("<AppendedData encoding=\"raw\">"), std::string::npos);
  EXPECT_EQ(doc.find("format=\"ascii\""), std::string::npos);
  std::string why;
  const std::string text = python(d, kReadVti, {vti.string()}, &why);
  ASSERT_FALSE(text.empty()) << why;
  std::istringstream in(text);
  long nx = 0, ny = 0, nz = 0;
  double h = 0, density_sum = 0;
  in >> nx >> ny >> nz >> h >> density_sum;
  EXPECT_GT(nx, 1);
  EXPECT_GT(ny, 1);
  EXPECT_EQ(nz, 1);
  // 30 discs of R = 5 mm, steel (2D: the mass of a sphere per grain; density per unit depth).
  const double mass = 30 * 4.0 / 3.0 * 3.14159265358979 * 1.25e-7 * 7700;
  EXPECT_NEAR(density_sum * h * h, mass, 1e-5 * mass);
  std::vector<std::string> arrays;
  double time = NAN;
  for (std::string word; in >> word;) {
    if (word == "array") {
      std::string name, type, tuples;
      in >> name >> type >> tuples;
      arrays.push_back(name + " " + type);
      EXPECT_EQ(std::stol(tuples), nx * ny) << name;
    } else if (word == "time") {
      in >> time;
    }
  }
  for (const char* a : {"density float", "solid_fraction float", "velocity float", "temperature float"})
    EXPECT_NE(std::find(arrays.begin(), arrays.end(), a), arrays.end()) << a << "\n" << text;
  EXPECT_TRUE(std::isfinite(time)) << text;
}

}  // namespace
