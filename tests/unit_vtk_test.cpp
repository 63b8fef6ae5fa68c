// The frame of a column and the ParaView writer: a resting column's frame
// (positions, contact forces that carry the weight, contacts, walls); the .vtp
// documents (binary, appended, zlib-compressed as VTK's writers do) have
// well-formed markup, one point per grain and the named arrays of the right
// lengths, decoded here as VTK's reader decodes them, equal to the frame's
// values in Float32; the walls are segments where the walls are; the .pvd lists
// its files in time order.
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <sstream>

#include <gtest/gtest.h>
#include <zlib.h>

#include "figure_test_support.hpp"
#include "vtk_test_support.hpp"
#include "shakedem/experiment/column/column.hpp"
#include "shakedem/observe/frame.hpp"
#include "shakedem/io/scenario.hpp"
#include "shakedem/io/vtk.hpp"

namespace {

using namespace shakedem;

// The paper's column (built-in scenario) with N grains, built at rest and initialized.
Simulation<2> resting_column(int balls) {
  Scenario s = default_scenario();
  s.model.column.balls = balls;
  finalize(s);
  Simulation<2> sim(s.model.sim, {s.model.column.material});
  build_column(sim, s.model.column, column_equilibrium_overlaps(s.model.column, s.model.sim.gravity_m_s2));
  sim.initialize();
  return sim;
}

using vtk_test::data_array;
using vtk_test::Vtp;
using vtk_test::inflate_array;
using vtk_test::split_vtp;
using vtk_test::u64_at;
using figure_test::attribute;

TEST(Frame, RestingColumnCarriesItsWeight) {
  const Simulation<2> sim = resting_column(3);
  const Frame f = capture_frame(sim);
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(f.dimension, 2);
  EXPECT_EQ(f.time_s, 0.0);
  for (std::size_t i = 0; i < 3; ++i) {
    const double mg = sim.state().mass[i] * 9.81;
    SCOPED_TRACE(i);
    EXPECT_EQ(f.position[i][0], 0.0);
    EXPECT_EQ(f.position[i][1], sim.state().pos[3 + i]);
    EXPECT_EQ(f.radius[i], 12.5e-3);
    // At rest the contacts carry the grain's weight: contact force = -m g.
    EXPECT_NEAR(f.contact_force[i][1], mg, 1e-6 * mg);
    EXPECT_NEAR(f.contact_force[i][0], 0.0, 1e-12);
    EXPECT_EQ(f.velocity[i][1], 0.0);
  }
  // Plate + the grain above; below + above; below only (the tube leaves a clearance).
  EXPECT_EQ(f.contacts, (std::vector<int>{2, 2, 1}));
  ASSERT_EQ(f.walls.size(), 3u);
  EXPECT_EQ(f.walls[0].name, "plate");
  EXPECT_NEAR(f.wall_level("plate"), 0.0, 1e-15);
  EXPECT_TRUE(std::isnan(f.wall_level("lid")));
}

TEST(Vtk, GrainsDocumentHasOnePointPerGrainAndTheArrays) {
  const Frame f = capture_frame(resting_column(4));
  const std::string doc = vtp_grains(f);
  const Vtp v = split_vtp(doc);
  EXPECT_EQ(figure_test::xml_problem(v.markup), "");
  EXPECT_EQ(v.tail, "\n  </AppendedData>\n</VTKFile>\n");
  EXPECT_NE(doc.find("<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\" "
                     "compressor=\"vtkZLibDataCompressor\">"),
            std::string::npos);
  EXPECT_EQ(attribute(doc, "NumberOfPoints"), "4");
  EXPECT_EQ(attribute(doc, "NumberOfVerts"), "1");  // one poly-vertex of all grains
  EXPECT_EQ(data_array(doc, "radius"), (std::vector<double>(4, static_cast<float>(12.5e-3))));
  EXPECT_EQ(data_array(doc, "id"), (std::vector<double>{0, 1, 2, 3}));
  EXPECT_EQ(data_array(doc, "contacts"), (std::vector<double>{2, 2, 2, 1}));
  for (const char* vec : {"velocity", "angular_velocity", "contact_force", "position"})
    EXPECT_EQ(data_array(doc, vec).size(), 12u) << vec;
  EXPECT_EQ(data_array(doc, "connectivity"), (std::vector<double>{0, 1, 2, 3}));
  EXPECT_EQ(data_array(doc, "offsets"), (std::vector<double>{4}));
  EXPECT_EQ(data_array(doc, "TimeValue"), (std::vector<double>{0.0}));
  const auto pos = data_array(doc, "position");
  ASSERT_EQ(pos.size(), 12u);
  EXPECT_EQ(pos[3 * 3 + 1], static_cast<float>(f.position[3][1]));  // the top grain's height, in Float32
  // The vectors rounded to Float32, then to 12 significant bits: within 2^-12 + 2^-24 of the value.
  const auto force = data_array(doc, "contact_force");
  EXPECT_NE(force[1], 0.0);
  EXPECT_LE(std::abs(force[1] - f.contact_force[0][1]), (std::ldexp(1.0, -12) + std::ldexp(1.0, -24)) * std::abs(f.contact_force[0][1]));
  // Every array is in the appended section: no inline values.
  EXPECT_EQ(v.markup.find("format=\"ascii\""), std::string::npos);
  EXPECT_EQ(v.markup.find("Float64\" Name=\"position"), std::string::npos);
}

// Arrays longer than a block (32768 bytes) are cut into blocks, the last one
// partial; the time is exact (Float64); a non-finite value is written as 0.
TEST(Vtk, LongArraysSpanBlocksAndDecodeExactly) {
  Frame f = capture_frame(resting_column(2));
  const std::size_t n = 5000;  // positions: 60000 bytes, two blocks
  f.position.resize(n), f.velocity.resize(n), f.angular_velocity.resize(n), f.contact_force.resize(n);
  f.radius.resize(n, 1e-3), f.contacts.resize(n, 300);
  for (std::size_t i = 0; i < n; ++i) f.position[i] = {1e-4 * static_cast<double>(i), 0.25 + 1e-7 * i, -0.5};
  f.velocity[7][2] = std::nan("");
  for (std::size_t i = 0; i < n; ++i) f.velocity[i][0] = 1.0 + 1e-6 * static_cast<double>(i);
  f.time_s = 0.1234567890123;
  const std::string doc = vtp_grains(f);
  const Vtp v = split_vtp(doc);
  EXPECT_EQ(figure_test::xml_problem(v.markup), "");
  const std::string tag = doc.substr(doc.find("Name=\"position\""));
  std::uint64_t blocks = 0;
  const std::string bytes = inflate_array(v.appended, std::stoull(attribute(tag, "offset")), &blocks);
  EXPECT_EQ(blocks, 2u);
  EXPECT_EQ(bytes.size(), 12 * n);
  const auto pos = data_array(doc, "position");
  ASSERT_EQ(pos.size(), 3 * n);
  for (std::size_t i : {std::size_t{0}, std::size_t{2730}, n - 1}) {
    EXPECT_EQ(pos[3 * i], static_cast<float>(f.position[i][0])) << i;
    EXPECT_EQ(pos[3 * i + 1], static_cast<float>(f.position[i][1])) << i;
  }
  const auto vel = data_array(doc, "velocity");
  EXPECT_EQ(vel[3 * 7 + 2], 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double want = f.velocity[i][0], got = vel[3 * i];
    if (!(std::abs(got - want) <= (std::ldexp(1.0, -12) + std::ldexp(1.0, -24)) * want)) {
      ADD_FAILURE() << i << ": " << got << " vs " << want;
      break;
    }
    const auto bits = std::bit_cast<std::uint32_t>(static_cast<float>(got));
    if ((bits & 0xffu) != 0) {
      ADD_FAILURE() << i << ": the low byte of a rounded value is not 0";
      break;
    }
  }
  EXPECT_EQ(data_array(doc, "contacts")[n - 1], 255.0);  // UInt8: at most 255
  EXPECT_EQ(data_array(doc, "TimeValue"), (std::vector<double>{0.1234567890123}));
  EXPECT_EQ(data_array(doc, "offsets"), (std::vector<double>{static_cast<double>(n)}));
  const auto ids = data_array(doc, "connectivity");
  ASSERT_EQ(ids.size(), n);
  EXPECT_EQ(ids[n - 1], static_cast<double>(n - 1));
  // Far smaller than ASCII Float64 (about 200 bytes per grain).
  EXPECT_LT(doc.size(), 40 * n);
}

TEST(Vtk, WallsAreSegmentsWhereTheWallsAre) {
  const Frame f = capture_frame(resting_column(2));
  const Bounds box = frame_box(f, 0.01, 0.05);
  const std::string doc = vtp_walls(f, box);
  EXPECT_EQ(figure_test::xml_problem(split_vtp(doc).markup), "");
  EXPECT_EQ(attribute(doc, "NumberOfLines"), "3");
  const auto p = data_array(doc, "position");
  ASSERT_EQ(p.size(), 18u);  // 3 segments x 2 points x 3 components
  // The plate: horizontal at y = 0 across the box.
  EXPECT_NEAR(p[1], 0.0, 1e-15);
  EXPECT_NEAR(p[4], 0.0, 1e-15);
  EXPECT_NEAR(std::min(p[0], p[3]), box.lo[0], 1e-7);
  EXPECT_NEAR(std::max(p[0], p[3]), box.hi[0], 1e-7);
  // The tube: vertical at x = -+(R + clearance), up to the top of the box.
  const double half = 12.5e-3 + 0.1e-3;
  EXPECT_NEAR(p[6], -half, 1e-7);
  EXPECT_NEAR(p[9], -half, 1e-7);
  EXPECT_NEAR(p[12], half, 1e-7);
  EXPECT_NEAR(std::max(p[7], p[10]), box.hi[1], 1e-7);
  EXPECT_EQ(data_array(doc, "wall_id"), (std::vector<double>{0, 1, 2}));
}

TEST(Vtk, CollectionListsItsFilesInTimeOrder) {
  const std::string doc = pvd_collection({{0.0, 0, "c/grains_000000.vtp"}, {0.0, 1, "c/walls_000000.vtp"},
                                          {0.005, 0, "c/grains_000001.vtp"}, {0.005, 1, "c/walls_000001.vtp"}});
  EXPECT_EQ(figure_test::xml_problem(doc), "");
  EXPECT_NE(doc.find("type=\"Collection\""), std::string::npos);
  EXPECT_NE(doc.find("timestep=\"0.005\" group=\"\" part=\"0\" file=\"c/grains_000001.vtp\""), std::string::npos);
}

TEST(Vtk, SeriesWritesTheFramesAndTheIndex) {
  figure_test::fs::path dir = figure_test::fs::temp_directory_path() / ("shakedem_vtk_" + std::to_string(::getpid()));
  figure_test::fs::remove_all(dir);
  figure_test::fs::create_directories(dir);
  Frame f = capture_frame(resting_column(2));
  VtkSeries series(dir, "column");
  series.add(f);
  f.time_s = 0.01;
  series.add(f);
  series.finish();
  EXPECT_EQ(series.frames(), 2);
  for (const char* name : {"column/grains_000000.vtp", "column/walls_000000.vtp", "column/grains_000001.vtp",
                           "column/walls_000001.vtp", "column.pvd"}) {
    ASSERT_TRUE(figure_test::fs::exists(dir / name)) << name;
    const std::string text = figure_test::slurp(dir / name);
    EXPECT_EQ(figure_test::xml_problem(std::string(name).ends_with(".pvd") ? text : split_vtp(text).markup),
              "")
        << name;
  }
  EXPECT_NE(figure_test::slurp(dir / "column.pvd").find("timestep=\"0.01\" group=\"\" part=\"1\""), std::string::npos);
  figure_test::fs::remove_all(dir);
}

TEST(XmlCheck, RejectsWhatIsNotWellFormed) {
  EXPECT_EQ(figure_test::xml_problem("<?xml version=\"1.0\"?>\n<a x=\"1\"><b/><c>t &amp; u</c></a>\n"), "");
  EXPECT_NE(figure_test::xml_problem("<a><b></a></b>"), "");
  EXPECT_NE(figure_test::xml_problem("<a x=1></a>"), "");
  EXPECT_NE(figure_test::xml_problem("<a>&nbsp;</a>"), "");
  EXPECT_NE(figure_test::xml_problem("<a></a><b></b>"), "");
  EXPECT_NE(figure_test::xml_problem("<a>"), "");
}

}  // namespace
