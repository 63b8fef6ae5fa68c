// The vertical cylinder wall (geometry/walls/cylinder.hpp), the proof that a
// wall shape is one file: its geometry at chosen points; a radial impact on
// it is the impact on the tangent plane (same law, same 1D motion: equal to
// round-off); a grain running round the inside of the container keeps the
// overlap whose Hertz force is its centripetal force, and its angular
// momentum about the axis (the wall's force is radial); its ParaView piece;
// a 2D cylinder is refused.
#include <cmath>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "shakedem/engine/simulation.hpp"
#include "shakedem/geometry/wall.hpp"
#include "shakedem/io/vtk.hpp"
#include "shakedem/observe/frame.hpp"

namespace {

using shakedem::Simulation;
using shakedem::SimulationOptions;
using V3 = shakedem::Vec<3>;

constexpr double kR = 5e-3;    // grain radius [m]
constexpr double kRc = 50e-3;  // container radius [m]

TEST(CylinderWall, DistanceAndInwardNormal) {
  const shakedem::Cylinder<3> in{1.0, 2.0, 10.0, true};
  V3 m;
  // A point 5 m from the axis along (3, 4) / 5, at any height.
  EXPECT_DOUBLE_EQ(in.placed(0.7).probe(V3{{4.0, 6.0, -3.0}}, m), 5.0);
  EXPECT_DOUBLE_EQ(m[0], -0.6);
  EXPECT_DOUBLE_EQ(m[1], -0.8);
  EXPECT_EQ(m[2], 0.0);
  EXPECT_DOUBLE_EQ(in.placed(0.0).distance(V3{{4.0, 6.0, 9.0}}), 5.0);
  const shakedem::Cylinder<3> out{1.0, 2.0, 10.0, false};  // a pillar: the grains outside
  EXPECT_DOUBLE_EQ(out.placed(0.0).probe(V3{{13.0, 2.0, 0.0}}, m), 2.0);
  EXPECT_DOUBLE_EQ(m[0], 1.0);
  EXPECT_DOUBLE_EQ(m[1], 0.0);
  // On the axis: the distance R_c, no normal (no grain smaller than R_c touches).
  EXPECT_DOUBLE_EQ(in.placed(0.0).probe(V3{{1.0, 2.0, 0.0}}, m), 10.0);
  EXPECT_EQ(m, V3{});
  // The drive moves it along the vertical axis.
  EXPECT_EQ(shakedem::vertical_cylinder<3>("c", 0, 0, 1).motion_axis(), (V3{{0.0, 0.0, 1.0}}));
}

SimulationOptions options(double dissipation_s, const char* tangential) {
  SimulationOptions o;
  o.dt_s = 1e-7;
  o.gravity_m_s2 = 0.0;
  o.contact.dissipation_s = dissipation_s;
  o.contact.tangential = tangential;
  o.report_restitution = false;
  return o;
}

struct Impact {
  double restitution, x, t_contact_end;
};

// A grain at the centre's height 0 moving radially (+x) at v into a wall
// whose surface is at x = R_c: the cylinder about the z axis, or the plane
// n = -x, n . x = -R_c. It starts 0.1 mm from contact.
Impact radial_impact(bool cylinder, double v) {
  Simulation<3> sim(options(1e-6, "haff_werner"));
  if (cylinder) sim.add_wall(shakedem::vertical_cylinder<3>("container", 0.0, 0.0, kRc));
  else sim.add_wall(shakedem::plane_wall<3>("tangent", V3{{-1.0, 0.0, 0.0}}, -kRc));
  sim.add_particle(V3{{kRc - kR - 1e-4, 0.0, 0.0}}, kR, 0, V3{{v, 0.0, 0.0}});
  sim.initialize();
  Impact r{0, 0, 0};
  bool touched = false;
  sim.run(sim.steps_for(1e-4 / v + 5e-4), [&](const Simulation<3>& s) {  // the approach, then 0.5 ms (over ten contact times)
    const bool touching = s.wall_overlap(0, 0) > 0.0;
    if (touching) touched = true;
    if (touched && !touching && r.t_contact_end == 0.0) r.t_contact_end = s.time();
    return true;
  });
  r.restitution = -sim.state().velocity(0)[0] / v;
  r.x = sim.state().position(0)[0];
  return r;
}

TEST(CylinderWall, ARadialImpactIsTheImpactOnTheTangentPlane) {
  for (double v : {0.05, 0.5}) {
    const Impact c = radial_impact(true, v), p = radial_impact(false, v);
    ASSERT_GT(c.t_contact_end, 0.0) << "no contact at v = " << v;
    // The same force law on the same 1D motion: the distance R_c - x against
    // x . n - (-R_c) and the normal -x: equal up to the round-off of the two
    // expressions, a few ulps of the velocity.
    EXPECT_NEAR(c.restitution, p.restitution, 1e-12) << v;
    EXPECT_NEAR(c.x, p.x, 1e-15) << v;
    EXPECT_EQ(c.t_contact_end, p.t_contact_end) << v;
    EXPECT_GT(c.restitution, 0.5);
    EXPECT_LT(c.restitution, 1.0);
  }
}

TEST(CylinderWall, AGrainRunningRoundTheInsideKeepsItsCentripetalOverlap) {
  // Elastic Hertz, no friction: the wall's force is radial, rho xi^(3/2)
  // with rho = (4/3) E* sqrt(R). In steady circular motion at speed v on the
  // radius r = R_c - R + xi it is the centripetal force m v^2 / r.
  Simulation<3> sim(options(0.0, "frictionless"));
  sim.add_wall(shakedem::vertical_cylinder<3>("container", 0.0, 0.0, kRc));
  const shakedem::Material steel{};
  const double m = 4.0 / 3.0 * std::numbers::pi * kR * kR * kR * steel.density_kg_m3;
  const double rho = shakedem::hertz_prefactor(shakedem::effective_modulus(steel, steel), kR);
  const double v = 1.0;  // [m/s]
  double xi = 0.0;       // fixed point of xi = (m v^2 / (rho r))^(2/3): contracts by ~xi / r per pass
  for (int k = 0; k < 50; ++k) xi = std::pow(m * v * v / (rho * (kRc - kR + xi)), 2.0 / 3.0);
  const double r0 = kRc - kR + xi;
  sim.add_particle(V3{{r0, 0.0, 0.0}}, kR, 0, V3{{0.0, v, 0.0}});
  sim.initialize();
  const double lz0 = m * r0 * v;
  const double period = 2.0 * std::numbers::pi * r0 / v;
  double worst_xi = 0.0, worst_l = 0.0;
  sim.run_every(sim.steps_for(period), 100, [&](const Simulation<3>& s) {
    worst_xi = std::max(worst_xi, std::abs(s.wall_overlap(0, 0) - xi));
    const V3 x = s.state().position(0), u = s.state().velocity(0);
    worst_l = std::max(worst_l, std::abs(m * (x[0] * u[1] - x[1] * u[0]) - lz0));
    return true;
  });
  // One orbit later the grain is back where it started.
  const V3 x = sim.state().position(0);
  EXPECT_NEAR(x[0], r0, 1e-6 * r0);
  EXPECT_NEAR(x[1], 0.0, 1e-6 * r0);
  // The overlap (about 1.5 um) stays within 1 % of the closed form: the grain
  // starts in the radial equilibrium, and the integrator's error over 3e6
  // steps of 1e-7 s (contact oscillation period about 60 us, 600 steps) is
  // far below that; a normal off by an angle a would change the radial force
  // by a factor cos a and pump a radial oscillation of the same relative size.
  EXPECT_LT(worst_xi, 1e-2 * xi) << "xi = " << xi;
  // A radial force has no torque about the axis: L_z is conserved to the
  // integrator's round-off (a normal tilted by 1e-6 rad would change it by ~1e-6 relative per orbit).
  EXPECT_LT(worst_l, 1e-9 * lz0);
}

TEST(CylinderWall, ItsParaViewPieceIsATubeOfQuads) {
  Simulation<3> sim(options(1e-6, "haff_werner"));
  sim.add_wall(shakedem::horizontal_plate<3>("floor", 0.0));
  sim.add_wall(shakedem::vertical_cylinder<3>("container", 0.0, 0.0, kRc));
  sim.add_particle(V3{{0.0, 0.0, kR}}, kR);
  sim.initialize();
  const shakedem::Frame f = shakedem::capture_frame(sim);
  const shakedem::Bounds box = shakedem::frame_box(f, kR, 4 * kR);
  EXPECT_NEAR(box.lo[0], -kRc - kR, 1e-15);  // the container widens the box
  EXPECT_NEAR(box.hi[1], kRc + kR, 1e-15);
  const std::string doc = shakedem::vtp_walls(f, box);
  // The floor's rectangle and the cylinder's 48 faces.
  EXPECT_NE(doc.find("NumberOfPolys=\"49\""), std::string::npos) << doc.substr(0, 400);
  EXPECT_NE(doc.find("NumberOfPoints=\"100\""), std::string::npos);
}

TEST(CylinderWall, IsRefusedIn2D) {
  Simulation<2> sim{SimulationOptions{}};
  try {
    sim.add_wall(shakedem::vertical_cylinder<2>("pipe", 0.0, 0.0, 1.0));
    FAIL() << "no ParameterError";
  } catch (const shakedem::ParameterError& e) {
    EXPECT_EQ(std::string(e.what()), "wall.pipe.shape = cylinder: a cylinder wall needs dimension 3");
  }
}

}  // namespace
