// `shakedem run` (issue 3): a time series of one driven column to
// DIR/series.csv, with a header carrying each column's unit, one row per
// output interval, and the values the model defines (the plate follows the
// drive law, the column starts in its static equilibrium).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_test_support.hpp"

namespace {

using cli_test::ScratchDir;

constexpr double kPi = std::numbers::pi;
constexpr double kR = 12.5e-3, kDensity = 7700.0, kG = 9.81;
const double kMass = 4.0 / 3.0 * kPi * kR * kR * kR * kDensity;

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  int col(const std::string& name) const {
    for (std::size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return static_cast<int>(k);
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};

Table read_table(const cli_test::fs::path& p) {
  Table t;
  const auto lines = cli_test::lines_of(cli_test::read_file(p));
  if (lines.empty()) return t;
  t.header = cli_test::split(lines[0], ',');
  for (std::size_t k = 1; k < lines.size(); ++k) {
    std::vector<double> row;
    for (const auto& cell : cli_test::split(lines[k], ',')) row.push_back(std::stod(cell));
    t.rows.push_back(row);
  }
  return t;
}

TEST(CliRun, SeriesHasUnitsAndFollowsTheDrive) {
  ScratchDir dir;
  // Ramp protocol: A e(t) cos(w t) with e over T = 10 periods; 0.25 s at
  // 1e-4 s per row (the default interval).
  const double a = 1e-3, f = 12.0, duration = 0.25, interval = 1e-4;
  const auto r = cli_test::run({"run", "--balls", "2", "--amplitude", "1e-3", "--frequency", "12", "--duration",
                                "0.25", "--out", (dir / "out").string()},
                               dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  const Table t = read_table(dir / "out" / "series.csv");
  // time, plate height, each grain's height first; then the top contact's
  // overlap and force and the energies (more columns may follow).
  ASSERT_GE(t.header.size(), 8u);
  EXPECT_EQ(t.header[0], "time_s");
  EXPECT_EQ(t.header[1], "plate_y_m");
  EXPECT_EQ(t.header[2], "y0_m");
  EXPECT_EQ(t.header[3], "y1_m");
  for (const char* c : {"top_overlap_m", "top_force_n", "kinetic_energy_j", "potential_energy_j"})
    EXPECT_NE(std::find(t.header.begin(), t.header.end(), c), t.header.end()) << c;
  // Every column's unit is in its name.
  for (const auto& h : t.header) {
    bool unit = false;
    for (const char* u : {"_s", "_m", "_n", "_j", "_m_s", "_m_s2", "_rad", "_rad_s", "_hz"}) unit = unit || h.ends_with(u);
    EXPECT_TRUE(unit) << h;
  }
  // One row at t = 0 and one per interval.
  ASSERT_EQ(t.rows.size(), static_cast<std::size_t>(std::llround(duration / interval)) + 1);
  for (const auto& row : t.rows) ASSERT_EQ(row.size(), t.header.size());

  const int ct = t.col("time_s"), cp = t.col("plate_y_m"), cy0 = t.col("y0_m"), cy1 = t.col("y1_m");
  const int cf = t.col("top_force_n"), cxi = t.col("top_overlap_m"), ck = t.col("kinetic_energy_j");
  const double w = 2 * kPi * f, ramp = 10.0 / f;
  for (std::size_t k = 0; k < t.rows.size(); ++k) {
    const auto& row = t.rows[k];
    const double time = row[ct];
    EXPECT_NEAR(time, k * interval, 1e-9);
    // The plate follows the drive law (printed with 12 significant digits).
    const double e = time < ramp ? 0.5 * (1 - std::cos(kPi * time / ramp)) : 1.0;
    EXPECT_NEAR(row[cp], a * e * std::cos(w * time), 1e-14) << "t = " << time;
  }
  // At t = 0: the column at rest in its Hertz equilibrium. The top contact
  // (grain-grain, R_eff = R/2) carries m g; rho = 2 Y sqrt(R/2) / (3 (1 - nu^2)).
  const auto& first = t.rows.front();
  EXPECT_NEAR(first[cf], kMass * kG, 1e-7 * kMass * kG);
  const double rho = 2 * 210e9 * std::sqrt(kR / 2) / (3 * (1 - 0.29 * 0.29));
  EXPECT_NEAR(first[cxi], std::pow(kMass * kG / rho, 2.0 / 3.0), 1e-6 * first[cxi]);
  EXPECT_NEAR(first[cy1] - first[cy0], 2 * kR - first[cxi], 1e-12);
  EXPECT_EQ(first[ck], 0.0);
  // The last column: the centre of mass above the plate. Equal grains: the
  // mean height minus the plate (each printed to 12 digits, ~1e-14 m here);
  // at rest at t = 0, 2R - xi0 - xi1 / 2 with the plate contact's Hertz
  // overlap xi0 (load 2 m g, R_eff = R: rho0 = 2 Y sqrt(R) / (3 (1 - nu^2))).
  ASSERT_EQ(t.header.back(), "com_height_m");
  const int cc = t.col("com_height_m");
  for (const auto& row : t.rows) EXPECT_NEAR(row[cc], 0.5 * (row[cy0] + row[cy1]) - row[cp], 1e-12);
  const double rho0 = 2 * 210e9 * std::sqrt(kR) / (3 * (1 - 0.29 * 0.29));
  const double xi0 = std::pow(2 * kMass * kG / rho0, 2.0 / 3.0);
  EXPECT_NEAR(first[cc], 2 * kR - xi0 - 0.5 * first[cxi], 1e-12);
  // Below the onset (Gamma = A w^2/g = 0.58 < 1) the top grain stays on: its
  // force stays positive and the grains move with the plate, by ~A.
  for (const auto& row : t.rows) {
    EXPECT_GT(row[cf], 0.0);
    EXPECT_NEAR(row[cy0] - row[cp], first[cy0] - first[cp], 1e-6);
  }
  EXPECT_NE(r.out.find("never separated"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2501 rows"), std::string::npos) << r.out;
  // The scenario used is recorded next to the series, and leaves no temporary file.
  EXPECT_TRUE(cli_test::fs::exists(dir / "out" / "scenario.toml"));
  EXPECT_EQ(cli_test::temporary_files(dir / "out"), 0);
}

TEST(CliRun, ReportsTheFirstSeparation) {
  ScratchDir dir;
  // Gamma = 1.30 at 18 Hz, A = 1 mm: the top grain separates near the end of the
  // 10-period ramp (0.556 s), where e(t) Gamma first reaches ~1.
  const auto r = cli_test::run({"run", "--balls", "2", "--amplitude", "1e-3", "--frequency", "18", "--duration", "0.6",
                                "--out", (dir / "out").string()},
                               dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto pos = r.out.find("first separated at t = ");
  ASSERT_NE(pos, std::string::npos) << r.out;
  const double t_sep = std::stod(r.out.substr(pos + 23));
  // e(t) * 1.30 = 1 at t = T acos(1 - 2/1.30)/pi = 0.376 s (quasi-static);
  // separation within the following period, near an acceleration minimum.
  const double gamma = 1e-3 * std::pow(2 * kPi * 18, 2) / kG;
  const double t_qs = (10.0 / 18) * std::acos(1 - 2 / gamma) / kPi;
  EXPECT_GT(t_sep, t_qs - 1.0 / 18);
  EXPECT_LT(t_sep, t_qs + 1.0 / 18);
  // The series goes on after the separation (the run lasts its duration).
  const auto lines = cli_test::lines_of(cli_test::read_file(dir / "out" / "series.csv"));
  EXPECT_EQ(lines.size(), 1u + 6001u);
}

// run --gamma G with --frequency (A follows) or --amplitude (f follows), from
// A w^2 = G g; scenario.toml (a bed's frequency, the amplitude) and run.json
// (a column's frequency) record the derived value. All three, or --gamma alone: exit 2.
TEST(CliRun, GammaWithFrequencyOrAmplitude) {
  ScratchDir d;
  const auto column = [&](std::vector<std::string> drive, const std::string& out) {
    std::vector<std::string> a{"run", "--balls", "2", "--duration", "0.01", "--no-figures", "--out", (d / out).string()};
    a.insert(a.end(), drive.begin(), drive.end());
    return cli_test::run(a, d.path());
  };
  const auto by_f = column({"--gamma", "2", "--frequency", "20"}, "f");
  ASSERT_EQ(by_f.code, 0) << by_f.err;
  const double w = 2.0 * kPi * 20.0, a_expected = 2.0 * kG / (w * w);
  const std::string toml = cli_test::read_file(d / "f" / "scenario.toml");
  const auto at = toml.find("\namplitude_m = ");
  ASSERT_NE(at, std::string::npos) << toml;
  EXPECT_NEAR(std::stod(toml.substr(at + 15)), a_expected, 1e-15) << toml;
  const auto by_a = column({"--gamma", "2", "--amplitude", "1e-3"}, "a");
  ASSERT_EQ(by_a.code, 0) << by_a.err;
  const double f_expected = std::sqrt(2.0 * kG / 1e-3) / (2.0 * kPi);
  const std::string json = cli_test::read_file(d / "a" / "run.json");
  const auto fat = json.find("\"frequency_hz\": ");
  ASSERT_NE(fat, std::string::npos) << json;
  EXPECT_NEAR(std::stod(json.substr(fat + 16)), f_expected, 1e-9) << json;
  for (const auto& bad : {std::vector<std::string>{"--gamma", "2", "--amplitude", "1e-3", "--frequency", "20"},
                          std::vector<std::string>{"--gamma", "2"}}) {
    const auto r = column(bad, "bad");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(cli_test::count_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("--gamma = 2: give it with exactly one of --frequency [Hz] and --amplitude [m]"),
              std::string::npos)
        << r.err;
  }
  // A bed: the derived frequency is its [bed_run] frequency_hz.
  const auto bed = cli_test::run({"run", "--scenario", "bed", "--grains", "12", "--gamma", "1.5", "--amplitude",
                                  "1e-3", "--duration", "0.05", "--no-figures", "--cache-dir", (d / "cache").string(),
                                  "--out", (d / "bed").string()},
                                 d.path());
  ASSERT_EQ(bed.code, 0) << bed.err;
  const std::string bed_toml = cli_test::read_file(d / "bed" / "scenario.toml");
  const auto bat = bed_toml.find("\nfrequency_hz = ");
  ASSERT_NE(bat, std::string::npos) << bed_toml;
  EXPECT_NEAR(std::stod(bed_toml.substr(bat + 16)), std::sqrt(1.5 * kG / 1e-3) / (2.0 * kPi), 1e-9) << bed_toml;
}

}  // namespace
