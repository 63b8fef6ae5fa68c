// Pictures of the grains (issue 35): a bed run's folder gets bed_snapshots.csv
// (the grains at the phases of the last whole drive period) and its figure
// bed_snapshots.{png,svg}, 2D and 3D; `plot DIR` redraws it; --no-figures
// keeps the table only; --movie writes an animated GIF of the last periods
// (bed_movie.gif, from bed_movie.csv) and refuses one that is too big; the
// column's snapshots say how much their gaps are magnified, and its figures
// number the grains as its tables do (from 0).
#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_test_support.hpp"
#include "figure_test_support.hpp"

namespace {

namespace fs = std::filesystem;
using cli_test::read_file;
using cli_test::run;
using cli_test::ScratchDir;

// A small bed: 6 drive periods at 20 Hz (the last whole one from t = 0.25 s).
std::vector<std::string> bed_args(const ScratchDir& d, int dimension, const std::string& out) {
  return {"run",        "--scenario", "bed", "--dimension", std::to_string(dimension), "--grains",
          dimension == 3 ? "100" : "60", "--width", dimension == 3 ? "0.04" : "0.05", "--frequency", "20",
          "--amplitude", "2e-3", "--duration", "0.3", "--out", (d / out).string(), "--cache-dir",
          (d / "cache").string()};
}

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int col(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  }
};
Table read_table(const fs::path& p) {
  Table t;
  const std::vector<std::string> lines = cli_test::lines_of(read_file(p));
  if (lines.empty()) return t;
  t.header = cli_test::split(lines[0], ',');
  for (std::size_t k = 1; k < lines.size(); ++k)
    if (!lines[k].empty()) t.rows.push_back(cli_test::split(lines[k], ','));
  return t;
}

void expect_whole_figure(const fs::path& dir, const std::string& name) {
  EXPECT_TRUE(figure_test::png_info(dir / (name + ".png")).valid) << name << ".png: not a whole PNG";
  const std::string svg = read_file(dir / (name + ".svg"));
  const auto end = svg.rfind("</svg>");
  ASSERT_NE(end, std::string::npos) << name << ".svg";
  EXPECT_EQ(svg.find_first_not_of(" \t\r\n", end + 6), std::string::npos) << name << ".svg";
}

// The table has `phases` instants of `grains` rows each, one drive period
// apart at most, at phases k 360 / phases degrees (to the nearest step).
void expect_snapshot_table(const fs::path& csv, int phases, int grains, int dimension) {
  const Table t = read_table(csv);
  ASSERT_EQ(t.header, (std::vector<std::string>{"phase", "time_s", "phase_deg", "plate_m", "grain", "x_m", "y_m",
                                                "z_m", "r_m", "speed_m_s"}));
  ASSERT_EQ(t.rows.size(), static_cast<std::size_t>(phases * grains));
  std::map<int, std::vector<int>> grains_of;
  for (const auto& r : t.rows) {
    const int k = std::stoi(r[0]);
    grains_of[k].push_back(std::stoi(r[4]));
    EXPECT_NEAR(std::stod(r[2]), 360.0 * k / phases, 0.1) << "phase " << k;
    EXPECT_GE(std::stod(r[1]), 0.25 - 1e-6);
    EXPECT_LT(std::stod(r[1]), 0.30);
    EXPECT_NEAR(std::stod(r[8]), 0.005, 1e-9);
    if (dimension == 2) {
      EXPECT_EQ(std::stod(r[7]), 0.0);
    } else {
      EXPECT_GT(std::stod(r[7]), 0.0);
    }
  }
  ASSERT_EQ(grains_of.size(), static_cast<std::size_t>(phases));
  for (auto& [k, ids] : grains_of) {
    std::sort(ids.begin(), ids.end());
    for (int i = 0; i < grains; ++i) EXPECT_EQ(ids[static_cast<std::size_t>(i)], i) << "phase " << k;
  }
}

TEST(CliPictures, A2DBedRunDrawsItsGrainsAtSixPhasesAndPlotRedrawsThem) {
  ScratchDir d;
  const cli_test::Result r = run(bed_args(d, 2, "a"), d.path());
  ASSERT_EQ(r.code, 0) << r.err;
  const fs::path a = d / "a";
  expect_snapshot_table(a / "bed_snapshots.csv", 6, 60, 2);
  expect_whole_figure(a, "bed_snapshots");
  const std::string svg = read_file(a / "bed_snapshots.svg");
  for (const char* label : {"N = 60 discs", "Γ", "20 Hz", "ωt = 60°", "speed |v| [m/s]"})
    EXPECT_NE(svg.find(label), std::string::npos) << label;
  EXPECT_NE(read_file(a / ".shakedem-files").find("file bed_snapshots.csv"), std::string::npos);
  EXPECT_NE(read_file(a / "index.html").find("bed_snapshots.png"), std::string::npos);
  EXPECT_FALSE(fs::exists(a / "bed_movie.gif")) << "a movie only with --movie";
  // plot DIR draws it again from the table.
  fs::remove(a / "bed_snapshots.png");
  fs::remove(a / "bed_snapshots.svg");
  const cli_test::Result p = run({"plot", a.string()}, d.path());
  ASSERT_EQ(p.code, 0) << p.err;
  expect_whole_figure(a, "bed_snapshots");
  // --no-figures: the table, not the figure.
  const cli_test::Result n = [&] {
    auto args = bed_args(d, 2, "n");
    args.push_back("--no-figures");
    return run(args, d.path());
  }();
  ASSERT_EQ(n.code, 0) << n.err;
  EXPECT_TRUE(fs::exists(d / "n" / "bed_snapshots.csv"));
  EXPECT_FALSE(fs::exists(d / "n" / "bed_snapshots.png"));
  EXPECT_EQ(read_file(d / "n" / "bed_snapshots.csv"), read_file(a / "bed_snapshots.csv"));
}

// Past svg_max_discs discs in all (default 20,000: Bizon's 60,000 spheres made a
// 1.8 GB SVG in 130 s) the SVG says so instead of drawing them; the PNG draws
// every grain. The 2D bed's 60 discs at 6 phases with the limit set to 100,
// through the script the run left in its folder.
TEST(CliPictures, AnSvgOfTooManyDiscsSaysSoAndThePngDrawsThemAll) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) GTEST_SKIP() << "no gnuplot";
  ScratchDir d;
  const cli_test::Result r = run(bed_args(d, 2, "a"), d.path());
  ASSERT_EQ(r.code, 0) << r.err;
  const fs::path a = d / "a";
  const std::string all = read_file(a / "bed_snapshots.svg");
  EXPECT_EQ(all.find("more than this vector figure draws"), std::string::npos);
  const std::string cmd = "cd '" + a.string() +
                          "' && gnuplot -e 'svg_max_discs = 100' -c plots/bed_snapshots.gp 2 60 0.002 20 3.22 "
                          "0.05 box >/dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  expect_whole_figure(a, "bed_snapshots");
  const std::string few = read_file(a / "bed_snapshots.svg");
  EXPECT_NE(few.find("60 grains at 6 phases: 360 discs, more than this vector figure draws (100"), std::string::npos)
      << few;
  EXPECT_NE(few.find("Every grain is in bed_snapshots.png."), std::string::npos);
  EXPECT_LT(few.size() * 20, all.size()) << "the SVG drew the discs anyway";
}

TEST(SlowCliPictures, A3DBedRunDrawsSideAndTopViewsAtFourPhases) {
  ScratchDir d;
  const cli_test::Result r = run(bed_args(d, 3, "b"), d.path());
  ASSERT_EQ(r.code, 0) << r.err;
  const fs::path b = d / "b";
  expect_snapshot_table(b / "bed_snapshots.csv", 4, 100, 3);
  // Each phase's rows from the lowest grain to the highest (the top view draws the highest last).
  const Table t = read_table(b / "bed_snapshots.csv");
  for (std::size_t k = 1; k < t.rows.size(); ++k)
    if (t.rows[k][0] == t.rows[k - 1][0]) {
      EXPECT_LE(std::stod(t.rows[k - 1][7]), std::stod(t.rows[k][7])) << k;
    }
  expect_whole_figure(b, "bed_snapshots");
  const std::string svg = read_file(b / "bed_snapshots.svg");
  for (const char* label : {"N = 100 spheres (3D)", "side view (x-z)", "top view (x-y)", "centre height z [mm]",
                            "speed |v| [m/s]", "ωt = 270°"})
    EXPECT_NE(svg.find(label), std::string::npos) << label;
}

TEST(SlowCliPictures, MovieIsAnAnimatedGifOfTheLastThreePeriods) {
  ScratchDir d;
  auto args = bed_args(d, 2, "m");
  args.push_back("--movie");
  const cli_test::Result r = run(args, d.path());
  ASSERT_EQ(r.code, 0) << r.err;
  const fs::path m = d / "m";
  const Table t = read_table(m / "bed_movie.csv");
  ASSERT_EQ(t.col("frame"), 0);
  ASSERT_EQ(t.rows.size(), 60u * 60u) << "3 periods x 20 frames x 60 grains";
  EXPECT_NEAR(std::stod(t.rows.front()[1]), 0.15, 1e-6) << "from the start of the last 3 whole periods";
  EXPECT_EQ(t.rows.back()[0], "59");
  const std::string gif = read_file(m / "bed_movie.gif");
  ASSERT_GT(gif.size(), 100u);
  EXPECT_EQ(gif.substr(0, 6), "GIF89a");
  EXPECT_EQ(gif.back(), '\x3b') << "the GIF trailer";
  // One graphic control extension (21 F9 04) per frame.
  int frames = 0;
  for (std::size_t at = gif.find("\x21\xf9\x04"); at != std::string::npos; at = gif.find("\x21\xf9\x04", at + 1))
    ++frames;
  EXPECT_GE(frames, 30) << "an animation of many frames";
  EXPECT_NE(read_file(m / ".shakedem-files").find("file bed_movie.gif"), std::string::npos);
  EXPECT_NE(read_file(m / "index.html").find("<img src=\"bed_movie.gif\""), std::string::npos);
  // plot DIR draws the movie again.
  fs::remove(m / "bed_movie.gif");
  ASSERT_EQ(run({"plot", m.string()}, d.path()).code, 0);
  EXPECT_EQ(read_file(m / "bed_movie.gif").substr(0, 6), "GIF89a");
}

// A run stopped inside the last period and resumed to its end has the
// phases before the stop from the checkpoint: the same table as one run.
TEST(CliPictures, AResumedRunHasTheSameSnapshotsAsOneRun) {
  ScratchDir d;
  ASSERT_EQ(run(bed_args(d, 2, "one"), d.path()).code, 0);
  auto args = bed_args(d, 2, "two");
  args[14] = "0.27";  // --duration: to the middle of the last period (phases 0, 60 and 120 degrees done)
  args.insert(args.end(), {"--checkpoint-interval", "0.05", "--no-figures"});
  const cli_test::Result a = run(args, d.path());
  ASSERT_EQ(a.code, 0) << a.err;
  const cli_test::Result b =
      run({"run", "--resume", (d / "two").string(), "--duration", "0.3", "--no-figures"}, d.path());
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(read_file(d / "two" / "bed.csv"), read_file(d / "one" / "bed.csv"));
  EXPECT_EQ(read_file(d / "two" / "bed_snapshots.csv"), read_file(d / "one" / "bed_snapshots.csv"));
}

TEST(CliPictures, ATooBigMovieIsRefusedBeforeAnythingRuns) {
  ScratchDir d;
  auto args = bed_args(d, 2, "big");
  args[6] = "2000";  // --grains: 60 frames x 2000 grains
  args.push_back("--movie");
  const cli_test::Result r = run(args, d.path());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--movie: 60 frames x 2000 grains"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("at most 100000"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "big")) << "no folder for a refused run";
  EXPECT_FALSE(fs::exists(d / "cache")) << "nothing settled";
  // A column has no movie.
  const cli_test::Result c = run({"run", "--balls", "2", "--frequency", "16", "--duration", "0.01", "--movie", "--out",
                                  (d / "col").string()},
                                 d.path());
  EXPECT_EQ(c.code, 2) << c.err;
  EXPECT_NE(c.err.find("--movie: only with a bed run"), std::string::npos) << c.err;
}

TEST(CliPictures, TheColumnsSnapshotsSayTheirMagnificationAndNumberGrainsFromZero) {
  ScratchDir d;
  const cli_test::Result r = run({"run", "--balls", "20", "--amplitude", "2e-3", "--frequency", "15", "--protocol",
                                  "paper", "--duration", "0.5", "--out", (d / "c").string()},
                                 d.path());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string svg = read_file(d / "c" / "snapshots.svg");
  EXPECT_NE(svg.find("gaps between balls magnified 10×"), std::string::npos) << "the largest gap is 0.44 mm";
  EXPECT_NE(svg.find("gaps drawn 10× as wide"), std::string::npos);
  const std::string heights = read_file(d / "c" / "run_heights.svg");
  EXPECT_NE(heights.find("grain 19 (top"), std::string::npos) << "the top grain is series.csv's y19_m";
  EXPECT_NE(heights.find("grain 18 (second from top"), std::string::npos);
  EXPECT_EQ(heights.find("grain 20"), std::string::npos);
  EXPECT_NE(read_file(d / "c" / "series.csv").find(",y19_m,"), std::string::npos);
}

}  // namespace
