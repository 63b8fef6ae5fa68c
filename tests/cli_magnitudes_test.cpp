// Values far outside a laboratory's range (apps/magnitudes.cpp): one warning
// line each, up front, naming the option or key, the value with its unit and
// the likely mistake; the run goes on with its usual exit code. Values in the
// laboratory's range say nothing.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_test_support.hpp"

namespace {

using cli_test::run;
using cli_test::ScratchDir;

int warnings(const std::string& err) {
  int n = 0;
  for (const std::string& line : cli_test::lines_of(err)) n += line.starts_with("shakedem: warning: ");
  return n;
}
bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// A short column run of 2 balls into d/out, driven by `drive`.
cli_test::Result column_run(const ScratchDir& d, const std::string& out, const std::vector<std::string>& drive) {
  std::vector<std::string> args{"run", "--balls", "2", "--no-figures", "--out", (d / out).string()};
  args.insert(args.end(), drive.begin(), drive.end());
  return run(args, d.path());
}

TEST(CliMagnitudes, AnAmplitudeInMetresWarnsOnceAndTheRunGoesOn) {
  ScratchDir d;
  const auto r = column_run(d, "a", {"--amplitude", "1", "--frequency", "10", "--duration", "0.01"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(warnings(r.err), 1) << r.err;  // the amplitude; not also Gamma = 403 that follows from it
  EXPECT_TRUE(has(r.err, "warning: --amplitude = 1 m, more than 0.1 m")) << r.err;
  EXPECT_TRUE(has(r.err, "did you mean millimetres? 1 m = 1000 mm")) << r.err;
  EXPECT_EQ(cli_test::lines_of(r.err).front().find("shakedem: warning: "), 0u) << "said before the run: " << r.err;
  const auto fine = column_run(d, "b", {"--amplitude", "1e-3", "--frequency", "10", "--duration", "0.01"});
  EXPECT_EQ(fine.code, 0) << fine.err;
  EXPECT_EQ(warnings(fine.err), 0) << fine.err;
}

TEST(CliMagnitudes, GammaAndFrequencyBeyondAShakerWarn) {
  ScratchDir d;
  // 5 cm at 30 Hz: Gamma = 181, each value alone plausible.
  const auto g = column_run(d, "g", {"--amplitude", "0.05", "--frequency", "30", "--duration", "0.005"});
  EXPECT_EQ(g.code, 0) << g.err;
  EXPECT_EQ(warnings(g.err), 1) << g.err;
  EXPECT_TRUE(has(g.err, "warning: Gamma = A w^2 / g (A: --amplitude = 0.05 m, f: --frequency = 30 Hz) = 181")) << g.err;
  const auto f = column_run(d, "f", {"--amplitude", "1e-9", "--frequency", "20000", "--duration", "0.001"});
  EXPECT_EQ(f.code, 0) << f.err;
  EXPECT_TRUE(has(f.err, "warning: --frequency = 20000 Hz, more than 10000 Hz")) << f.err;
  EXPECT_TRUE(has(f.err, "rad/s")) << f.err;
}

TEST(CliMagnitudes, ABedInMillimetresWarnsBeforeItSettles) {
  ScratchDir d;
  // 5 "mm" grains in a 100 "mm" box, typed as metres: said before the settling starts,
  // which then cannot settle them in 0.5 s (exit 3; at the default 10 s it took that long
  // to advise a longer settling).
  const auto r = run({"run", "--scenario", "bed", "--grains", "4", "--radius", "5", "--width", "100",
                      "--compaction-periods", "0", "--settle-max-time", "0.5", "--duration", "0.01", "--no-figures", "--cache-dir",
                      (d / "cache").string(), "--out", (d / "bed").string()},
                     d.path());
  EXPECT_TRUE(has(r.err, "warning: --radius = 5 m, more than 0.1 m")) << r.err;
  EXPECT_TRUE(has(r.err, "warning: --width = 100 m, more than 10 m")) << r.err;
  EXPECT_TRUE(has(r.err, "did you mean millimetres")) << r.err;
  const auto lines = cli_test::lines_of(r.err);
  ASSERT_GE(lines.size(), 2u) << r.err;
  EXPECT_TRUE(lines[0].starts_with("shakedem: warning: ") && lines[1].starts_with("shakedem: warning: ")) << r.err;
  EXPECT_EQ(warnings(r.err), 2) << r.err;
  EXPECT_EQ(r.code, 3) << r.err;
}

TEST(CliMagnitudes, AStatesGridAboveGamma100Warns) {
  ScratchDir d;
  const std::vector<std::string> grid{"states", "--gamma", "150", "--frequency", "30", "--balls", "2", "--jobs", "1",
                                      "--observe-periods", "4", "--transient-periods", "1", "--ramp-periods", "1",
                                      "--no-figures", "--out", (d / "s").string()};
  const auto r = run(grid, d.path());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.err, "warning: --gamma = 150, more than 100")) << r.err;
  EXPECT_EQ(warnings(r.err), 1) << r.err;
  // Refused (a folder holding the user's file): the refusal alone, one line, as bad input is.
  cli_test::fs::create_directories(d / "t");
  cli_test::write_file(d / "t" / "states.csv", "the user's\n");
  std::vector<std::string> refused = grid;
  refused.back() = (d / "t").string();
  const auto t = run(refused, d.path());
  EXPECT_EQ(t.code, 2) << t.err;
  EXPECT_EQ(cli_test::count_lines(t.err), 1) << t.err;
  EXPECT_EQ(cli_test::read_file(d / "t" / "states.csv"), "the user's\n");
}

}  // namespace
