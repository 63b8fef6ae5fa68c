// `shakedem run --scenario bed` and `onset --scenario bed` as a user runs them:
// bad bed input exits 2 naming the option; a run writes bed.csv (header with
// units, one row per period) and a ParaView series, settles once and loads the
// settled bed from the cache the second time; it draws bed_periods.{png,svg}
// (not with --no-figures; a missing gnuplot exits 4 and keeps bed.csv).
// `onset --scenario bed --out DIR` writes its runs, the rigid body's curve and
// bed_onset.{png,svg}; --out is refused for the column's onset.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_test_support.hpp"
#include "figure_test_support.hpp"

namespace {

using cli_test::run;
using cli_test::ScratchDir;

std::vector<std::string> small_bed(const ScratchDir& d) {
  return {"--scenario", "bed", "--grains", "30", "--width", "0.05", "--cache-dir", (d / "cache").string()};
}

// The program run with SHAKEDEM_GNUPLOT naming no program.
cli_test::Result run_without_gnuplot(const std::vector<std::string>& args, const ScratchDir& d) {
  ::setenv("SHAKEDEM_GNUPLOT", "/nonexistent/gnuplot", 1);
  cli_test::Result r = run(args, d.path());
  ::unsetenv("SHAKEDEM_GNUPLOT");
  return r;
}

void expect_exit2_naming(std::vector<std::string> args, const std::string& key) {
  ScratchDir d;
  const std::vector<std::string> base = {"run", "--scenario", "bed", "--frequency", "20", "--duration", "0.1",
                                         "--out", (d / "out").string(), "--cache-dir", (d / "cache").string()};
  args.insert(args.begin(), base.begin(), base.end());
  const cli_test::Result r = run(args, d.path());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(key), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(d / "cache")) << "nothing settled for bad input";
}

TEST(CliBed, BadInputExits2NamingTheOption) {
  expect_exit2_naming({"--grains", "-3"}, "--grains");
  expect_exit2_naming({"--radius-max", "0.004"}, "--radius-max");
  expect_exit2_naming({"--width", "0.005"}, "--width");
  expect_exit2_naming({"--dimension", "4"}, "--dimension = 4");
  expect_exit2_naming({"--compaction-periods", "-1"}, "--compaction-periods");
  expect_exit2_naming({"--compaction-gamma", "0"}, "--compaction-gamma");
  expect_exit2_naming({"--compaction-amplitude", "-1e-3"}, "--compaction-amplitude");
  ScratchDir d;
  const cli_test::Result r = run({"onset", "--scenario", "heap"}, d.path());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--scenario"), std::string::npos) << r.err;
  const cli_test::Result c = run({"onset", "--grains", "20"}, d.path());
  EXPECT_EQ(c.code, 2);
  EXPECT_NE(c.err.find("--scenario bed"), std::string::npos) << c.err;
  const cli_test::Result p = run({"onset", "--compaction-periods", "5"}, d.path());
  EXPECT_EQ(p.code, 2);
  EXPECT_NE(p.err.find("--compaction-periods: only with --scenario bed"), std::string::npos) << p.err;
}

// The time step: a scenario file's integrator.dt_s is used (not silently
// replaced by the bed's default 2e-6 s); --dt overrides the file.
TEST(CliBed, TimeStepFromTheScenarioFileOrDt) {
  ScratchDir d;
  cli_test::write_file(d / "dt.toml", "[integrator]\ndt_s = 1.5e-6\n");
  const std::vector<std::string> base = {"run",    "--frequency", "20", "--duration",
                                         "0.02", "--out",       (d / "out").string()};
  for (const auto& [extra, expect] :
       {std::pair<std::vector<std::string>, std::string>{{}, "dt = 2e-06 s"},
        {{(d / "dt.toml").string()}, "dt = 1.5e-06 s"},
        {{(d / "dt.toml").string(), "--dt", "1e-6"}, "dt = 1e-06 s"}}) {
    std::vector<std::string> args = base;
    for (const std::string& a : small_bed(d)) args.push_back(a);
    for (const std::string& a : extra) args.push_back(a);
    const cli_test::Result r = run(args, d.path());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE((r.out + r.err).find(expect), std::string::npos) << expect << "\n" << r.out << r.err;
  }
}

// The column's own options would be silently ignored by the bed: refused.
TEST(CliBed, ColumnOnlyOptionsAreRefusedWithTheBed) {
  expect_exit2_naming({"--balls", "5"}, "--balls: only with --scenario column");
  expect_exit2_naming({"--ramp-time", "1"}, "--ramp-time: only with --scenario column");
  expect_exit2_naming({"--snapshots", "0.05"}, "--snapshots: only with --scenario column");
  ScratchDir d;
  for (const std::string opt : {"--protocol", "--chirp-rate"}) {
    const cli_test::Result r =
        run({"onset", "--scenario", "bed", opt, opt == "--protocol" ? "paper" : "1", "--cache-dir",
             (d / "cache").string()},
            d.path());
    EXPECT_EQ(r.code, 2) << opt;
    EXPECT_NE(r.err.find(opt + ": only with --scenario column"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(d / "cache")) << "nothing settled for bad input";
}

TEST(CliBed, RunWritesPeriodsAndReusesTheSettledBed) {
  ScratchDir d;
  std::vector<std::string> args = {"run", "--frequency", "20", "--amplitude", "1e-3", "--duration", "0.2",
                                   "--out", (d / "out").string(), "--vtk", "--vtk-interval", "0.05"};
  for (const std::string& a : small_bed(d)) args.push_back(a);
  const cli_test::Result first = run(args, d.path());
  ASSERT_EQ(first.code, 0) << first.err;
  EXPECT_NE(first.err.find("settled and saved"), std::string::npos) << first.err;
  const std::string csv = cli_test::read_file(d / "out" / "bed.csv");
  EXPECT_EQ(csv.rfind("period,t_start_s,t_end_s,envelope,com_height_m,expansion_m,granular_temperature_m2_s2,"
                      "airborne_fraction,contacts_mean,samples\n",
                      0),
            0u)
      << csv;
  int lines = 0;
  for (char c : csv) lines += c == '\n';
  EXPECT_EQ(lines, 1 + 4) << csv;  // header + 4 periods of 50 ms
  EXPECT_TRUE(std::filesystem::exists(d / "out" / "bed.pvd"));
  EXPECT_EQ(cli_test::temporary_files(d / "out"), 0);
  // The figure of the periods, whole (no temporary left), and its script beside it.
  const auto png = figure_test::png_info(d / "out" / "bed_periods.png");
  EXPECT_TRUE(png.valid);
  EXPECT_GE(png.width, 600u);
  EXPECT_GE(png.height, 600u);
  EXPECT_GT(std::filesystem::file_size(d / "out" / "bed_periods.png"), 10000u);  // not a blank canvas
  EXPECT_EQ(figure_test::xml_problem(figure_test::slurp(d / "out" / "bed_periods.svg")), "");
  EXPECT_FALSE(std::filesystem::exists(d / "out" / "bed_periods.png.tmp"));
  EXPECT_TRUE(std::filesystem::exists(d / "out" / "plots" / "bed.gp"));
  EXPECT_NE(first.out.find("bed_periods.png"), std::string::npos) << first.out;

  const cli_test::Result second = run(args, d.path());
  ASSERT_EQ(second.code, 0) << second.err;
  EXPECT_NE(second.err.find("loaded"), std::string::npos) << second.err;
  EXPECT_EQ(cli_test::read_file(d / "out" / "bed.csv"), csv) << "same input, same numbers";
}

TEST(CliBed, FiguresAreOptionalAndAMissingGnuplotKeepsTheTable) {
  ScratchDir d;
  std::vector<std::string> args = {"run", "--frequency", "20", "--duration", "0.1", "--out", (d / "out").string()};
  for (const std::string& a : small_bed(d)) args.push_back(a);
  std::vector<std::string> no_figures = args;
  no_figures.push_back("--no-figures");
  const cli_test::Result quiet = run(no_figures, d.path());
  ASSERT_EQ(quiet.code, 0) << quiet.err;
  EXPECT_TRUE(std::filesystem::exists(d / "out" / "bed.csv"));
  EXPECT_FALSE(std::filesystem::exists(d / "out" / "bed_periods.png"));

  const cli_test::Result r = run_without_gnuplot(args, d);
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_NE(r.err.find("gnuplot (/nonexistent/gnuplot) not found"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bed.csv in"), std::string::npos) << r.err;
  EXPECT_TRUE(std::filesystem::exists(d / "out" / "bed.csv"));
  EXPECT_FALSE(std::filesystem::exists(d / "out" / "bed_periods.png"));
  EXPECT_FALSE(std::filesystem::exists(d / "out" / "bed_periods.png.tmp"));
}

TEST(CliBed, OnsetOutWritesTheRunsTheRigidCurveAndTheFigure) {
  ScratchDir d;
  std::vector<std::string> args = {"onset", "--json", "--out", (d / "out").string(), "--fmin", "14", "--fmax", "18",
                                   "--tolerance", "0.5"};
  for (const std::string& a : small_bed(d)) args.push_back(a);
  const cli_test::Result r = run(args, d.path());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.find('{'), 0u) << "stdout stays one JSON object: " << r.out;
  const auto rows = cli_test::lines_of(cli_test::read_file(d / "out" / "bed_onset.csv"));
  ASSERT_GE(rows.size(), 3u);
  EXPECT_EQ(rows[0], "frequency_hz,gamma,fluidized,max_airborne_fraction,max_expansion_m,"
                     "max_granular_temperature_m2_s2,steps");
  double last_f = 0.0;
  int fluidized = 0;
  for (std::size_t k = 1; k < rows.size(); ++k) {
    const double f = std::stod(rows[k]);
    EXPECT_GT(f, last_f) << "ascending frequency: " << rows[k];
    last_f = f;
    fluidized += rows[k].find(",1,") != std::string::npos;
  }
  EXPECT_GE(fluidized, 1);
  // The rigid body: no flight up to Gamma = 1, some above (experiment/bed/rigid_bed.hpp).
  const auto rigid = cli_test::lines_of(cli_test::read_file(d / "out" / "rigid_bed.csv"));
  ASSERT_EQ(rigid.size(), 1u + 400u);
  EXPECT_EQ(rigid[0], "gamma,flight_fraction");
  int above = 0;
  for (std::size_t k = 1; k < rigid.size(); ++k) {
    const double gamma = std::stod(rigid[k]);
    const double frac = std::stod(rigid[k].substr(rigid[k].find(',') + 1));
    if (gamma <= 1.0) {
      EXPECT_EQ(frac, 0.0) << rigid[k];
    } else if (gamma > 1.001) {
      EXPECT_GT(frac, 0.0) << rigid[k];
      ++above;
    }
  }
  EXPECT_GT(above, 0) << "the runs reach past Gamma = 1";
  const auto png = figure_test::png_info(d / "out" / "bed_onset.png");
  EXPECT_TRUE(png.valid);
  EXPECT_GE(png.width, 600u);
  EXPECT_GT(std::filesystem::file_size(d / "out" / "bed_onset.png"), 10000u);
  EXPECT_EQ(figure_test::xml_problem(figure_test::slurp(d / "out" / "bed_onset.svg")), "");
  EXPECT_TRUE(std::filesystem::exists(d / "out" / "plots" / "bed_onset.gp"));

  const cli_test::Result column = run({"onset", "--out", (d / "col").string()}, d.path());
  EXPECT_EQ(column.code, 2) << column.err;
  EXPECT_NE(column.err.find("--out: only with --scenario bed"), std::string::npos) << column.err;
  EXPECT_FALSE(std::filesystem::exists(d / "col"));
}

// A missing gnuplot: the answer is printed and the tables are kept (exit 4).
TEST(CliBed, OnsetOutWithoutGnuplotPrintsTheAnswerAndKeepsTheTables) {
  ScratchDir d;
  std::vector<std::string> args = {"onset", "--out", (d / "out").string(), "--fmin", "14", "--fmax", "18",
                                   "--tolerance", "2"};
  for (const std::string& a : small_bed(d)) args.push_back(a);
  const cli_test::Result r = run_without_gnuplot(args, d);
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_NE(r.out.find("onset frequency"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("bed_onset.csv and rigid_bed.csv in"), std::string::npos) << r.err;
  EXPECT_TRUE(std::filesystem::exists(d / "out" / "bed_onset.csv"));
  EXPECT_TRUE(std::filesystem::exists(d / "out" / "rigid_bed.csv"));
  EXPECT_FALSE(std::filesystem::exists(d / "out" / "bed_onset.png"));
  EXPECT_FALSE(std::filesystem::exists(d / "out" / "bed_onset.png.tmp"));
}

}  // namespace

// Without --cache-dir the settled beds go to $XDG_CACHE_HOME/shakedem, else
// ~/.cache/shakedem; with neither variable to ./results/cache, and it says so.
TEST(CliBed, TheDefaultCacheFollowsXdgThenHome) {
  namespace fs = std::filesystem;
  ScratchDir d;
  const std::vector<std::string> args{"run",        "--scenario", "bed", "--grains", "12", "--frequency", "20",
                                      "--duration", "0.02",       "--no-figures", "--out"};
  const auto bed_into = [&](const std::string& out) {
    std::vector<std::string> a = args;
    a.push_back((d / out).string());
    return run(a, d.path());
  };
  const auto cached = [](const fs::path& dir) {
    int n = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec)) n += e.path().extension() == ".ckpt";
    return n;
  };
  const std::string xdg = (d / "xdg").string(), home = (d / "home").string();
  {
    const cli_test::Env x("XDG_CACHE_HOME", xdg.c_str());
    const cli_test::Result r = bed_into("a");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(cached(d / "xdg" / "shakedem"), 1) << r.err;
    EXPECT_NE(r.err.find((d / "xdg" / "shakedem").string()), std::string::npos) << r.err;
  }
  {
    const cli_test::Env x("XDG_CACHE_HOME", "relative/is/ignored");
    const cli_test::Env h("HOME", home.c_str());
    const cli_test::Result r = bed_into("b");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(cached(d / "home" / ".cache" / "shakedem"), 1) << r.err;
    const cli_test::Result help = run({"run", "--help"}, d.path());
    EXPECT_NE(help.out.find("$XDG_CACHE_HOME/shakedem, else ~/.cache/shakedem"), std::string::npos) << help.out;
  }
  {
    const cli_test::Env x("XDG_CACHE_HOME", nullptr);
    const cli_test::Env h("HOME", nullptr);
    const fs::path before = fs::current_path();
    fs::current_path(d.path());
    const cli_test::Result r = bed_into("c");
    fs::current_path(before);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(cached(d / "results" / "cache"), 1) << r.err;
    EXPECT_NE(r.err.find("neither XDG_CACHE_HOME nor HOME is set"), std::string::npos) << r.err;
  }
}
