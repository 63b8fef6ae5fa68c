// The collision from a scenario file, as a user runs it: `shakedem scenario
// collision` prints the collision's default (rereadable: `collide FILE` gives
// what `collide` gives); `run FILE --out DIR` gives the same numbers as
// `collide --json` with the same parameters, to the last digit; the folder
// holds scenario.toml, run.json, collision.csv (the simulation beside the
// theory, which it matches to the integrator's error), and `run
// DIR/scenario.toml` reproduces collision.csv byte for byte; a column key in
// a collision file is refused with exit code 2; `plot DIR` redraws the folder.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "cli_test_support.hpp"
#include "scenario_test_support.hpp"

namespace {

using cli_test::read_file;
using cli_test::run;
using cli_test::ScratchDir;

// The default collision scenario with `edit` (from -> to) applied, written to DIR/NAME.
std::string collision_file(const ScratchDir& d, const std::string& name,
                           const std::vector<std::pair<std::string, std::string>>& edits = {}) {
  const cli_test::Result r = run({"scenario", "collision"}, d.path());
  EXPECT_EQ(r.code, 0) << r.err;
  std::string text = r.out;
  for (const auto& [from, to] : edits) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  const std::string path = (d / name).string();
  cli_test::write_file(path, text);
  return path;
}

// collision.csv as rows of fields (the header checked).
std::vector<std::vector<std::string>> csv_rows(const std::filesystem::path& p) {
  const std::vector<std::string> lines = cli_test::lines_of(read_file(p));
  EXPECT_FALSE(lines.empty());
  if (lines.empty()) return {};
  EXPECT_EQ(lines[0],
            "speed_m_s,restitution,restitution_theory,contact_time_s,contact_time_theory_s,max_overlap_m,"
            "dt_s,steps");
  std::vector<std::vector<std::string>> rows;
  for (std::size_t i = 1; i < lines.size(); ++i) rows.push_back(cli_test::split(lines[i], ','));
  return rows;
}

TEST(CliCollisionScenario, TheDefaultPrintsAndRereads) {
  ScratchDir d;
  const cli_test::Result r = run({"scenario", "collision"}, d.path());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("[experiment]\nkind = \"collision\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\n[collision]\n"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("[tube]"), std::string::npos);
  // Reread: the same collision as `collide` with its defaults, to the bit.
  const std::string file = collision_file(d, "c.toml");
  const cli_test::Result from_file = run({"collide", file, "--json"}, d.path());
  const cli_test::Result plain = run({"collide", "--json"}, d.path());
  ASSERT_EQ(from_file.code, 0) << from_file.err;
  ASSERT_EQ(plain.code, 0) << plain.err;
  EXPECT_EQ(from_file.out, plain.out);
  // The folder's scenario.toml is the file again (every key, the same values).
  const cli_test::Result a = run({"run", file, "--out", (d / "a").string(), "--no-figures"}, d.path());
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_EQ(scenario_test::body(read_file(d / "a" / "scenario.toml")), scenario_test::body(r.out));
}

TEST(CliCollisionScenario, RunGivesCollidesNumbersToTheLastDigit) {
  ScratchDir d;
  const std::string file = collision_file(d, "c.toml",
                                          {{"speed_m_s = 0.1 ", "speed_m_s = 0.05 "},
                                           {"radius_m = 0.0125 ", "radius_m = 0.01 "},
                                           {"dissipation_s = 3e-06 ", "dissipation_s = 5e-06 "}});
  const cli_test::Result a = run({"run", file, "--out", (d / "a").string(), "--no-figures"}, d.path());
  ASSERT_EQ(a.code, 0) << a.err;
  for (const char* f : {"scenario.toml", "run.json", "collision.csv", "collision_theory.csv", "index.html"})
    EXPECT_TRUE(std::filesystem::exists(d / "a" / f)) << f;
  const auto rows = csv_rows(d / "a" / "collision.csv");
  ASSERT_EQ(rows.size(), 1u);
  ASSERT_EQ(rows[0].size(), 8u);
  const cli_test::Result c =
      run({"collide", "--speed", "0.05", "--radius", "0.01", "--dissipation", "5e-6", "--json"}, d.path());
  ASSERT_EQ(c.code, 0) << c.err;
  const cli_test::Json j = cli_test::parse_json(c.out);
  // Both print 17 significant digits: equal doubles print the same text.
  EXPECT_EQ(std::stod(rows[0][1]), j["restitution"].number());
  EXPECT_EQ(std::stod(rows[0][2]), j["theory_restitution"].number());
  EXPECT_EQ(std::stod(rows[0][3]), j["contact_time_s"].number());
  EXPECT_EQ(std::stod(rows[0][5]), j["max_overlap_m"].number());
  EXPECT_EQ(std::stod(rows[0][6]), j["dt_s"].number());
  const cli_test::Json info = cli_test::parse_json(read_file(d / "a" / "run.json"));
  EXPECT_EQ(info["experiment"].string(), "collision");
  EXPECT_EQ(info["restitution"].number(), j["restitution"].number());
  // Again from the folder's own scenario.toml: the same table, byte for byte.
  const cli_test::Result b =
      run({"run", (d / "a" / "scenario.toml").string(), "--out", (d / "b").string(), "--no-figures"}, d.path());
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(read_file(d / "b" / "collision.csv"), read_file(d / "a" / "collision.csv"));
  // collide FILE --out DIR with an override: the override is in DIR/scenario.toml and its numbers.
  const cli_test::Result o =
      run({"collide", file, "--speeds", "0.05,0.2", "--out", (d / "o").string(), "--no-figures", "--json"}, d.path());
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(cli_test::count_lines(o.out), 2) << "one JSON object per speed, nothing else on stdout: " << o.out;
  EXPECT_NE(read_file(d / "o" / "scenario.toml").find("speeds_m_s = [0.05, 0.2] "), std::string::npos);
  const auto curve = csv_rows(d / "o" / "collision.csv");
  ASSERT_EQ(curve.size(), 2u);
  EXPECT_EQ(curve[0], rows[0]) << "the same collision at 0.05 m/s";
}

// Steel pair (the scenario's defaults), from the paper's eq. (17).
constexpr double kR = 12.5e-3;
double m_eff() { return 0.5 * 4.0 / 3.0 * std::numbers::pi * kR * kR * kR * 7700.0; }
double rho() { return 2.0 * 210e9 * std::sqrt(0.5 * kR) / (3.0 * (1.0 - 0.29 * 0.29)); }

// Hertz-Brilliantov over two decades and more of impact speed: each simulated
// restitution matches the theory (model/restitution_theory.hpp, accurate to
// 1e-6) to within the integrator's error at its step. As in
// physics_restitution_test.cpp: near the start and the end of a contact the
// force goes as a sqrt(xi) xi' (damping) and xi^(3/2) (elastic), which a
// polynomial integrator follows with a velocity error per contact edge of
// order a (dt/t0)^(3/2) + (dt/t0)^(5/2) (scaled units, measured coefficients
// 0.07 - 0.2). The scaled damping a = A_d (rho/m_eff)^(2/5) v^(1/5) grows with
// v, so the restitution falls with the speed.
TEST(CliCollisionScenario, HertzBrilliantovCurveMatchesTheTheory) {
  ScratchDir d;
  const std::string file = collision_file(d, "c.toml", {{"speeds_m_s = [] ", "speeds_m_s = [0.01, 0.1, 1, 3] "}});
  const cli_test::Result a = run({"run", file, "--out", (d / "a").string(), "--no-figures"}, d.path());
  ASSERT_EQ(a.code, 0) << a.err;
  const auto rows = csv_rows(d / "a" / "collision.csv");
  ASSERT_EQ(rows.size(), 4u);
  double previous = 1.0;
  for (const auto& r : rows) {
    const double v = std::stod(r[0]), e = std::stod(r[1]), e_th = std::stod(r[2]);
    const double tc = std::stod(r[3]), tc_th = std::stod(r[4]), dt = std::stod(r[6]);
    const double a_v = 3e-6 * std::pow(rho() / m_eff(), 0.4) * std::pow(v, 0.2);
    const double t0 = std::pow(m_eff() * v * v / rho(), 0.4) / v;
    const double bound = a_v * std::pow(dt / t0, 1.5) + std::pow(dt / t0, 2.5);
    EXPECT_NEAR(e, e_th, bound + 1e-6) << "v = " << v;
    EXPECT_NEAR(tc, tc_th, (std::pow(dt / t0, 1.5) + std::pow(dt / t0, 2.5) + 1e-6) * tc_th) << "v = " << v;
    EXPECT_LT(e, previous) << "restitution falls with the impact speed";
    previous = e;
  }
  // The theory's curve for the figure spans the speeds.
  const std::vector<std::string> curve = cli_test::lines_of(read_file(d / "a" / "collision_theory.csv"));
  EXPECT_EQ(curve.size(), 101u);
  EXPECT_EQ(curve[0], "speed_m_s,restitution_theory,contact_time_theory_s");
}

TEST(CliCollisionScenario, BadInputExitsWithCodeTwo) {
  ScratchDir d;
  struct Case {
    std::vector<std::pair<std::string, std::string>> edits;
    std::string message;
  };
  const Case cases[] = {
      {{{"[collision]\n", "[tube]\nenabled = false\n\n[collision]\n"}},
       "tube.enabled: only in a column scenario; this file holds a collision"},
      {{{"[collision]\n", "[plate]\namplitude_m = 0.001\n\n[collision]\n"}},
       "plate.amplitude_m: only in a column or bed scenario"},
      {{{"speeds_m_s = [] ", "speeds_m_s = [0.1, -2] "}}, "collision.speeds_m_s[1] = -2 m/s: must be finite and > 0"},
      {{{"radius_m = 0.0125 ", "radius_m = 0 "}}, "collision.radius_m = 0 m: must be finite and > 0"},
  };
  for (const Case& c : cases) {
    const std::string file = collision_file(d, "bad.toml", c.edits);
    const cli_test::Result r = run({"run", file, "--out", (d / "x").string()}, d.path());
    EXPECT_EQ(r.code, 2) << c.message << ": " << r.err;
    EXPECT_EQ(cli_test::count_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(d / "x")) << "nothing written for bad input";
    EXPECT_EQ(run({"collide", file}, d.path()).code, 2);
  }
  // The options of other experiments, and other experiments' commands.
  const std::string file = collision_file(d, "c.toml");
  const cli_test::Result f = run({"run", file, "--frequency", "10", "--out", (d / "x").string()}, d.path());
  EXPECT_EQ(f.code, 2);
  EXPECT_NE(f.err.find("--frequency: not an option of a collision run"), std::string::npos) << f.err;
  const cli_test::Result o = run({"onset", file}, d.path());
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("holds a collision"), std::string::npos) << o.err;
  const cli_test::Result s = run({"collide", "--speeds", "0.1,0"}, d.path());
  EXPECT_EQ(s.code, 2);
  EXPECT_NE(s.err.find("--speeds = 0 m/s"), std::string::npos) << s.err;
  const cli_test::Result b = run({"scenario", "bed"}, d.path());
  cli_test::write_file(d / "bed.toml", b.out);
  const cli_test::Result cb = run({"collide", (d / "bed.toml").string()}, d.path());
  EXPECT_EQ(cb.code, 2);
  EXPECT_NE(cb.err.find("holds a bed"), std::string::npos) << cb.err;
}

// A collision folder is a report: index.html with its figure, facts and
// scenario; `plot DIR` draws the figure again from the folder's tables.
TEST(CliCollisionScenario, PlotRedrawsACollisionFolder) {
  ScratchDir d;
  const std::string file = collision_file(d, "c.toml", {{"speeds_m_s = [] ", "speeds_m_s = [0.03, 0.3] "}});
  const cli_test::Result a = run({"run", file, "--out", (d / "a").string()}, d.path());
  ASSERT_EQ(a.code, 0) << a.err;
  const std::string index = read_file(d / "a" / "index.html");
  EXPECT_NE(index.find("collision_restitution.png"), std::string::npos) << index;
  EXPECT_NE(index.find("[collision]"), std::string::npos) << "the scenario is shown";
  EXPECT_NE(index.find("restitution_max"), std::string::npos) << "run.json's facts are shown";
  EXPECT_GT(std::filesystem::file_size(d / "a" / "collision_restitution.svg"), 1000u);
  const std::string table = read_file(d / "a" / "collision.csv");
  for (const char* f : {"collision_restitution.png", "collision_restitution.svg", "index.html", "collision_theory.csv"})
    std::filesystem::remove(d / "a" / f);
  const cli_test::Result p = run({"plot", (d / "a").string()}, d.path());
  ASSERT_EQ(p.code, 0) << p.err;
  EXPECT_GT(std::filesystem::file_size(d / "a" / "collision_restitution.png"), 1000u);
  EXPECT_TRUE(std::filesystem::exists(d / "a" / "collision_restitution.svg"));
  EXPECT_TRUE(std::filesystem::exists(d / "a" / "collision_theory.csv"));
  EXPECT_NE(read_file(d / "a" / "index.html").find("collision_restitution.png"), std::string::npos);
  EXPECT_EQ(read_file(d / "a" / "collision.csv"), table) << "plot does not simulate";
  const cli_test::Result e = run({"plot", (d / "a").string(), "--experiment", file}, d.path());
  EXPECT_EQ(e.code, 2);
  EXPECT_NE(e.err.find("--experiment"), std::string::npos) << e.err;
}

}  // namespace
