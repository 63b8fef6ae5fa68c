// gnuplot and the search path (issue 33, classes 6 and 10): a relative PATH entry
// never runs a program planted in the result folder (gnuplot runs there), the
// scripts start no other program (states_diagram.gp's awk), a timed-out gnuplot is
// killed with everything it started, a one-point state grid draws its figures and
// report, and a figure cut by a full disk is not published.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "cli_test_support.hpp"
#include "figure_test_support.hpp"

namespace {

namespace fs = std::filesystem;
using cli_test::read_file;
using cli_test::ScratchDir;

using cli_test::Env;

// An executable shell script.
void plant(const fs::path& file, const std::string& body) {
  fs::create_directories(file.parent_path());
  cli_test::write_file(file, "#!/bin/sh\n" + body);
  fs::permissions(file, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec);
}

bool have_gnuplot() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

// A short column run without figures: a folder `plot` can draw.
fs::path run_folder(const ScratchDir& dir, const std::string& name) {
  const fs::path out = dir / name;
  const auto r = cli_test::run({"run", "--balls", "2", "--amplitude", "1e-3", "--frequency", "16", "--duration",
                                "0.02", "--no-figures", "--out", out.string()},
                               dir.path());
  EXPECT_EQ(r.code, 0) << r.err;
  return out;
}

TEST(CliGnuplot, RelativePathEntriesDoNotRunAProgramPlantedInTheFolder) {
  if (!have_gnuplot()) GTEST_SKIP() << "no gnuplot";
  ScratchDir dir;
  const fs::path out = run_folder(dir, "r");
  const std::string mark = (dir / "PLANTED").string();
  for (const fs::path& p : {out / "gnuplot", out / "plots" / "gnuplot", out / "awk"})
    plant(p, "touch '" + mark + "'\nexit 1\n");
  Env path("PATH", ".::plots:" + std::string(std::getenv("PATH")));
  const auto r = cli_test::run({"plot", out.string()}, dir.path());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(mark)) << "a gnuplot planted in the result folder ran";
  EXPECT_TRUE(figure_test::png_info(out / "run_heights.png").valid);
}

TEST(CliGnuplot, StatesDiagramStartsNoAwkAndAOnePointGridIsDrawn) {
  if (!have_gnuplot()) GTEST_SKIP() << "no gnuplot";
  ScratchDir dir;
  const fs::path out = dir / "st";
  const std::string mark = (dir / "PLANTED").string();
  // The folder, before the command, holds an awk (which PATH's "." would find).
  plant(out / "awk", "touch '" + mark + "'\necho 0\n");
  Env path("PATH", ".:" + std::string(std::getenv("PATH")));
  // One point: a grid of one Gamma, one frequency, one size.
  const auto r = cli_test::run({"states", "--gamma", "2", "--frequency", "20", "--balls", "2", "--ramp-periods", "2",
                                "--transient-periods", "4", "--observe-periods", "8", "--out", out.string()},
                               dir.path());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(mark)) << "states_diagram.gp ran the folder's awk";
  EXPECT_TRUE(fs::exists(out / "index.html")) << r.err;
  for (const char* f : {"states_diagram", "states_bifurcation", "states_spectrum"}) {
    EXPECT_TRUE(figure_test::png_info(out / (std::string(f) + ".png")).valid) << f << ": " << r.err;
    EXPECT_NE(read_file(out / (std::string(f) + ".svg")).find("</svg>"), std::string::npos) << f;
  }
  // The published thresholds, each named in the key by its label (the CSV's first field).
  const std::string svg = read_file(out / "states_diagram.svg");
  const auto published = cli_test::lines_of(read_file(out / "published_boundaries.csv"));
  ASSERT_GE(published.size(), 2u);
  for (std::size_t k = 1; k < published.size(); ++k) {
    const std::string label = published[k].substr(0, published[k].find(','));
    EXPECT_NE(svg.find("<title>" + label + "</title>"), std::string::npos) << label;
  }
}

TEST(CliGnuplot, StatesWritesItsReportWhenGnuplotFails) {
  ScratchDir dir;
  const fs::path out = dir / "st";
  Env gp("SHAKEDEM_GNUPLOT", "/bin/false");
  const auto r = cli_test::run({"states", "--gamma", "2,3", "--frequency", "20", "--balls", "2", "--ramp-periods", "2",
                                "--transient-periods", "4", "--observe-periods", "8", "--out", out.string()},
                               dir.path());
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_TRUE(fs::exists(out / "index.html")) << r.err;
  EXPECT_TRUE(fs::exists(out / "states.csv"));
  // No empty line in the message: gnuplot printed nothing, the exit code is named.
  EXPECT_EQ(r.err.find("\n\n"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("shakedem: \n"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("exit code 1"), std::string::npos) << r.err;
}

// Running (a zombie waiting for its reaper is not).
bool alive(pid_t pid) {
  if (::kill(pid, 0) != 0) return false;
  const std::string stat = read_file("/proc/" + std::to_string(pid) + "/stat");
  const std::size_t at = stat.rfind(')');
  return at == std::string::npos || at + 2 >= stat.size() || stat[at + 2] != 'Z';
}

TEST(CliGnuplot, ATimedOutGnuplotIsKilledWithItsChildren) {
  ScratchDir dir;
  const fs::path out = run_folder(dir, "r");
  // A "gnuplot" that starts a child which outlives it unless its group is killed.
  const fs::path fake = dir / "bin" / "slowplot";
  plant(fake,
        "[ \"$1\" = --version ] && exit 0\n"
        "sleep 60 &\n"
        "echo $! > '" + (dir / "child.pid").string() + "'\n"
        "sleep 60\n");
  Env gp("SHAKEDEM_GNUPLOT", fake.string());
  Env timeout("SHAKEDEM_GNUPLOT_TIMEOUT", "1");
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = cli_test::run({"plot", out.string()}, dir.path());
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(20));
  EXPECT_NE(r.err.find("was stopped"), std::string::npos) << r.err;
  const pid_t child = std::atoi(read_file(dir / "child.pid").c_str());
  ASSERT_GT(child, 0);
  for (int k = 0; k < 200 && alive(child); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const bool survived = alive(child);
  if (survived) ::kill(child, SIGKILL);  // the test's own leftover
  EXPECT_FALSE(survived) << "gnuplot's child outlived the timeout";
}

TEST(CliGnuplot, AFigureCutByAFullDiskIsNotPublished) {
  if (!have_gnuplot()) GTEST_SKIP() << "no gnuplot";
  ScratchDir dir;
  const fs::path out = run_folder(dir, "r");
  // No file may grow past 6 kB (as on a full disk): the figures are cut, gnuplot exits 0.
  const auto r = cli_test::run({"plot", out.string()}, dir.path(), 6000);
  EXPECT_NE(r.code, 0) << r.out;
  for (const auto& e : fs::directory_iterator(out)) {
    const fs::path p = e.path();
    if (p.extension() == ".png") {
      EXPECT_TRUE(figure_test::png_info(p).valid) << p << " published cut";
    }
    if (p.extension() == ".svg") {
      EXPECT_NE(read_file(p).find("</svg>"), std::string::npos) << p << " published cut";
    }
  }
}

}  // namespace
