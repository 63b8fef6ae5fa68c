// What the program writes (issue 33, class 10): output that cannot reach stdout
// (`> /dev/full`) is exit 2 with a message, not 0; tables and figures take the
// mode the umask gives (not 0600); an exported deck runs at least one step; a
// plan that repeats a point computes and writes it once.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <string>
#include <vector>

#include "cli_test_support.hpp"

namespace {

namespace fs = std::filesystem;
using cli_test::read_file;
using cli_test::ScratchDir;

TEST(CliOutput, PrintingToAFullDeviceIsExit2) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  ScratchDir dir;
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"scenario"}, std::vector<std::string>{"scenario", "bed"},
        std::vector<std::string>{"calibrate", "--restitution", "0.9", "--speed", "0.1"}}) {
    const int code = cli_test::wait_for(cli_test::spawn(args, "/dev/full", dir / "err"));
    EXPECT_EQ(code, 2) << args[0] << ": " << read_file(dir / "err");
    EXPECT_NE(read_file(dir / "err").find("cannot write the output (stdout)"), std::string::npos)
        << read_file(dir / "err");
  }
}

mode_t mode_of(const fs::path& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 ? (st.st_mode & 0777) : 0;
}

TEST(CliOutput, FilesTakeTheModeOfTheUmask) {
  ScratchDir dir;
  for (const mode_t mask : {mode_t{022}, mode_t{027}}) {
    const mode_t old = ::umask(mask);  // the program inherits it
    std::string name = "r";
    name += std::to_string(mask);  // not "r" + to_string: g++ 12 warns of an overlap there (-Wrestrict)
    const fs::path out = dir / name;
    const auto r = cli_test::run({"run", "--balls", "2", "--amplitude", "1e-3", "--frequency", "16", "--duration",
                                  "0.02", "--out", out.string()},
                                 dir.path());
    ::umask(old);
    ASSERT_TRUE(r.code == 0 || r.code == 4) << r.err;
    for (const char* f : {"series.csv", "run.json", "scenario.toml", "index.html"})
      EXPECT_EQ(mode_of(out / f), 0666 & ~mask) << f << " with umask 0" << std::oct << mask;
    if (r.code == 0) {
      EXPECT_EQ(mode_of(out / "run_heights.png"), 0666 & ~mask);
    }
  }
}

TEST(CliOutput, ExportRefusesADeckOfNoSteps) {
  ScratchDir dir;
  const auto r = cli_test::run({"export", "lammps", "--frequency", "1e300", "--out", (dir / "d").string()}, dir.path());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--frequency = 1e+300 Hz"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("at most 1/dt"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "d" / "in.shakedem"));
  // Below the bound: accepted.
  const auto edge = cli_test::run({"export", "lammps", "--frequency", "5e5", "--out", (dir / "e").string()}, dir.path());
  EXPECT_EQ(edge.code, 0) << edge.err;
}

TEST(CliOutput, ARepeatedSweepPointIsComputedOnce) {
  ScratchDir dir;
  const fs::path out = dir / "sw";
  const auto r = cli_test::run({"sweep", "--balls", "1,1", "--amplitudes", "2e-3,2e-3", "--protocols", "ramp,ramp",
                                "--tolerance", "0.5", "--fmin", "8", "--fmax", "20", "--dt", "2e-6", "--out",
                                out.string()},
                               dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(cli_test::count_lines(read_file(out / "onset.csv")), 2) << read_file(out / "onset.csv");
}

}  // namespace
