// A bed from a scenario file, as a user runs it: `shakedem scenario bed`
// prints the bed's default; `run FILE.toml` runs the bed the file holds (the
// same numbers as the equivalent command-line flags); the folder holds
// scenario.toml, run.json and bed.csv, and `run DIR/scenario.toml` reproduces
// bed.csv byte for byte; the folder's index.html shows it and `plot DIR`
// redraws it.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_test_support.hpp"

namespace {

using cli_test::read_file;
using cli_test::run;
using cli_test::ScratchDir;

// The default bed scenario with a small box, written to DIR/bed.toml.
std::string small_bed_file(const ScratchDir& d) {
  const cli_test::Result r = run({"scenario", "bed"}, d.path());
  EXPECT_EQ(r.code, 0) << r.err;
  std::string text = r.out;
  const auto set = [&](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  set("grains = 100 ", "grains = 30 ");
  set("width_m = 0.1 ", "width_m = 0.05 ");
  set("duration_s = 0.5 ", "duration_s = 0.1 ");
  const std::string path = (d / "bed.toml").string();
  cli_test::write_file(path, text);
  return path;
}

TEST(CliBedScenario, ScenarioBedPrintsTheBedsDefault) {
  ScratchDir d;
  const cli_test::Result r = run({"scenario", "bed"}, d.path());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("[experiment]\nkind = \"bed\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\ndt_s = 2e-06 "), std::string::npos) << r.out;
  const cli_test::Result c = run({"scenario"}, d.path());
  ASSERT_EQ(c.code, 0);
  EXPECT_EQ(c.out.find("[bed]"), std::string::npos);
  const cli_test::Result bad = run({"scenario", "heap"}, d.path());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("experiment = heap"), std::string::npos) << bad.err;
}

TEST(CliBedScenario, ARunIsReproducedFromItsFolder) {
  ScratchDir d;
  const std::string file = small_bed_file(d);
  const std::string cache = (d / "cache").string();
  const cli_test::Result a = run({"run", file, "--out", (d / "a").string(), "--cache-dir", cache, "--no-figures"},
                                 d.path());
  ASSERT_EQ(a.code, 0) << a.err;
  for (const char* f : {"scenario.toml", "run.json", "bed.csv"})
    EXPECT_TRUE(std::filesystem::exists(d / "a" / f)) << f;
  const std::string json = read_file(d / "a" / "run.json");
  EXPECT_NE(json.find("\"experiment\": \"bed\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"frequency_hz\": 20"), std::string::npos) << json;
  // Again from the folder's own scenario.toml.
  const cli_test::Result b = run({"run", (d / "a" / "scenario.toml").string(), "--out", (d / "b").string(),
                                  "--cache-dir", cache, "--no-figures"},
                                 d.path());
  ASSERT_EQ(b.code, 0) << b.err;
  const std::string rows = read_file(d / "a" / "bed.csv");
  EXPECT_GT(rows.size(), 100u);
  EXPECT_EQ(read_file(d / "b" / "bed.csv"), rows);
  // The same bed by command-line flags gives the same numbers.
  const cli_test::Result c =
      run({"run", "--scenario", "bed", "--grains", "30", "--width", "0.05", "--frequency", "20", "--duration",
           "0.1", "--out", (d / "c").string(), "--cache-dir", cache, "--no-figures"},
          d.path());
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_EQ(read_file(d / "c" / "bed.csv"), rows);
  // Overrides on top of the file: --frequency replaces [bed_run] frequency_hz.
  const cli_test::Result e = run({"run", file, "--frequency", "25", "--out", (d / "e").string(), "--cache-dir",
                                  cache, "--no-figures"},
                                 d.path());
  ASSERT_EQ(e.code, 0) << e.err;
  EXPECT_NE(read_file(d / "e" / "scenario.toml").find("frequency_hz = 25 "), std::string::npos);
}

// A bed folder is a report: index.html with its figure, facts and scenario;
// `plot DIR` draws the figure again from bed.csv and scenario.toml.
TEST(CliBedScenario, PlotRedrawsABedFolder) {
  ScratchDir d;
  const std::string file = small_bed_file(d);
  const cli_test::Result a =
      run({"run", file, "--out", (d / "a").string(), "--cache-dir", (d / "cache").string()}, d.path());
  ASSERT_EQ(a.code, 0) << a.err;
  const std::string index = read_file(d / "a" / "index.html");
  EXPECT_NE(index.find("bed_periods.png"), std::string::npos) << index;
  EXPECT_NE(index.find("[bed_run]"), std::string::npos) << "the scenario is shown";
  EXPECT_NE(index.find("frequency_hz"), std::string::npos);
  std::filesystem::remove(d / "a" / "bed_periods.png");
  std::filesystem::remove(d / "a" / "index.html");
  const cli_test::Result p = run({"plot", (d / "a").string()}, d.path());
  ASSERT_EQ(p.code, 0) << p.err;
  EXPECT_GT(std::filesystem::file_size(d / "a" / "bed_periods.png"), 1000u);
  EXPECT_TRUE(std::filesystem::exists(d / "a" / "index.html"));
  const cli_test::Result e = run({"plot", (d / "a").string(), "--experiment", file}, d.path());
  EXPECT_EQ(e.code, 2);
  EXPECT_NE(e.err.find("--experiment"), std::string::npos) << e.err;
}

TEST(CliBedScenario, AColumnRunStillNeedsItsFrequencyAndDuration) {
  ScratchDir d;
  const cli_test::Result r = run({"run", "--balls", "2", "--duration", "0.1", "--out", (d / "o").string()}, d.path());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--frequency"), std::string::npos) << r.err;
  const cli_test::Result s = run({"run", "--balls", "2", "--frequency", "10", "--out", (d / "o").string()}, d.path());
  EXPECT_EQ(s.code, 2);
  EXPECT_NE(s.err.find("--duration"), std::string::npos) << s.err;
}

}  // namespace
