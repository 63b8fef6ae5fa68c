// The frame of a column and the ParaView writer: a resting column's frame
// (positions, contact forces that carry the weight, contacts, walls); the .vtp
// documents are well-formed XML with one point per grain and the named arrays
// of the right lengths; the walls are segments where the walls are; the .pvd
// lists its files in time order.
#include <cmath>
#include <numbers>
#include <sstream>

#include <gtest/gtest.h>

#include "figure_test_support.hpp"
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

// The values of the DataArray called `name` (whitespace-separated numbers).
std::vector<double> data_array(const std::string& doc, const std::string& name) {
  const std::size_t at = doc.find("Name=\"" + name + "\"");
  if (at == std::string::npos) return {};
  const std::size_t b = doc.find('>', at) + 1, e = doc.find('<', b);
  std::vector<double> out;
  std::istringstream in(doc.substr(b, e - b));
  for (double v; in >> v;) out.push_back(v);
  return out;
}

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
  EXPECT_EQ(figure_test::xml_problem(doc), "");
  EXPECT_EQ(attribute(doc, "NumberOfPoints"), "4");
  EXPECT_EQ(attribute(doc, "NumberOfVerts"), "4");
  EXPECT_EQ(data_array(doc, "radius").size(), 4u);
  EXPECT_EQ(data_array(doc, "id"), (std::vector<double>{0, 1, 2, 3}));
  EXPECT_EQ(data_array(doc, "contacts"), (std::vector<double>{2, 2, 2, 1}));
  for (const char* vec : {"velocity", "angular_velocity", "contact_force", "position"})
    EXPECT_EQ(data_array(doc, vec).size(), 12u) << vec;
  EXPECT_EQ(data_array(doc, "offsets"), (std::vector<double>{1, 2, 3, 4}));
  EXPECT_EQ(data_array(doc, "TimeValue"), (std::vector<double>{0.0}));
  const auto pos = data_array(doc, "position");
  EXPECT_NEAR(pos[3 * 3 + 1], f.position[3][1], 1e-12);  // the top grain's height
}

TEST(Vtk, WallsAreSegmentsWhereTheWallsAre) {
  const Frame f = capture_frame(resting_column(2));
  const Bounds box = frame_box(f, 0.01, 0.05);
  const std::string doc = vtp_walls(f, box);
  EXPECT_EQ(figure_test::xml_problem(doc), "");
  EXPECT_EQ(attribute(doc, "NumberOfLines"), "3");
  const auto p = data_array(doc, "position");
  ASSERT_EQ(p.size(), 18u);  // 3 segments x 2 points x 3 components
  // The plate: horizontal at y = 0 across the box.
  EXPECT_NEAR(p[1], 0.0, 1e-15);
  EXPECT_NEAR(p[4], 0.0, 1e-15);
  EXPECT_NEAR(std::min(p[0], p[3]), box.lo[0], 1e-12);
  EXPECT_NEAR(std::max(p[0], p[3]), box.hi[0], 1e-12);
  // The tube: vertical at x = -+(R + clearance), up to the top of the box.
  const double half = 12.5e-3 + 0.1e-3;
  EXPECT_NEAR(p[6], -half, 1e-12);
  EXPECT_NEAR(p[9], -half, 1e-12);
  EXPECT_NEAR(p[12], half, 1e-12);
  EXPECT_NEAR(std::max(p[7], p[10]), box.hi[1], 1e-12);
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
    EXPECT_EQ(figure_test::xml_problem(figure_test::slurp(dir / name)), "") << name;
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
