// `run --checkpoint-interval` and `run --resume DIR` (issue 21): a run of 2T
// equals a run of T resumed to 2T, byte for byte in every table and ParaView
// frame; SIGTERM and SIGINT write a checkpoint and the rows so far and exit
// 143 / 130; a checkpoint that does not belong to the folder is refused.
// (The threaded engine's continuation is tested in unit_checkpoint_test: the
// beds here are below the 1000 grains from which the loops run threaded.)
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "cli_test_support.hpp"

namespace {

namespace fs = std::filesystem;
using cli_test::read_file;
using cli_test::ScratchDir;

// Every table and frame below `a` equals its namesake below `b` (run.json
// aside: it holds the wall time; figures are not drawn; the folder's lock and
// its list of files, bookkeeping), and `b` has no file `a` lacks but the checkpoint.
void expect_same_folder(const fs::path& a, const fs::path& b, int at_least = 4) {
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), a);
    if (rel == "run.json" || rel == "checkpoint" || rel == ".shakedem.lock" || rel == ".shakedem-files" ||
        rel.extension() == ".png" ||
        rel.extension() == ".svg" || rel.extension() == ".html" || rel.extension() == ".gp")
      continue;
    ++files;
    ASSERT_TRUE(fs::exists(b / rel)) << rel;
    // The scenario records the thread count of the last session (results do not depend on it).
    const auto text = [&](const fs::path& p) {
      std::string out;
      for (const std::string& line : cli_test::lines_of(read_file(p)))
        if (rel != "scenario.toml" || !line.starts_with("threads")) out += line + "\n";
      return out;
    };
    EXPECT_TRUE(text(e.path()) == text(b / rel)) << rel << " differs";
  }
  for (const auto& e : fs::recursive_directory_iterator(b))
    if (e.is_regular_file() && e.path().filename() != "checkpoint" && e.path().filename() != ".shakedem.lock" &&
        e.path().filename() != ".shakedem-files") {
      EXPECT_TRUE(fs::exists(a / fs::relative(e.path(), b))) << e.path();
    }
  EXPECT_GE(files, at_least);
}

const std::vector<std::string> kColumn{
    "run",   "--balls",     "20",          "--amplitude", "2e-3",           "--frequency", "15",          "--protocol",
    "paper", "--snapshots", "0.004,0.012", "--vtk",       "--vtk-interval", "0.01",        "--no-figures"};

std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

TEST(CliResume, ColumnSplitAndResumedEqualsOneRun) {
  ScratchDir dir;
  const auto whole = cli_test::run(with(kColumn, {"--duration", "0.2", "--out", (dir / "whole").string()}), dir.path());
  ASSERT_EQ(whole.code, 0) << whole.err;
  const auto first = cli_test::run(
      with(kColumn, {"--duration", "0.05", "--checkpoint-interval", "0.02", "--out", (dir / "split").string()}),
      dir.path());
  ASSERT_EQ(first.code, 0) << first.err;
  EXPECT_NE(first.out.find("checkpoint at step 50000"), std::string::npos) << first.out;
  const auto rest =
      cli_test::run({"run", "--resume", (dir / "split").string(), "--duration", "0.2", "--no-figures"}, dir.path());
  ASSERT_EQ(rest.code, 0) << rest.err;
  EXPECT_NE(rest.out.find("resumed at step 50000"), std::string::npos) << rest.out;
  expect_same_folder(dir / "whole", dir / "split");
  // The first separation (at 1.5 ms, before the cut) kept across the resume.
  const auto line = [](const std::string& out) {
    const std::size_t at = out.find("top grain");
    return out.substr(at, out.find('\n', at) - at);
  };
  EXPECT_EQ(line(whole.out), line(rest.out));
  EXPECT_EQ(cli_test::temporary_files(dir / "split"), 0);
}

// The time [s] of the checkpoint an interrupted run left: its run.json's steps x dt = 1e-6 s.
double steps_of(const fs::path& run_json) { return cli_test::parse_json(read_file(run_json))["steps"].number(); }

void interrupt_then_resume(int sig, int code) {
  ScratchDir dir;
  const fs::path cut = dir / "cut";
  const pid_t pid =
      cli_test::spawn(with(kColumn, {"--duration", "60", "--out", cut.string()}), dir / "stdout", dir / "stderr");
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(cli_test::signal_once_running(cut, pid, sig));
  EXPECT_EQ(cli_test::wait_for(pid), code) << read_file(dir / "stderr");
  ASSERT_TRUE(fs::exists(cut / "checkpoint")) << read_file(dir / "stderr");
  EXPECT_NE(read_file(dir / "stderr").find("--resume"), std::string::npos) << read_file(dir / "stderr");
  EXPECT_EQ(cli_test::temporary_files(cut), 0);
  const double steps = steps_of(cut / "run.json");
  ASSERT_GT(steps, 0.0);
  ASSERT_LT(steps, 6e7) << "the run ended before the signal";
  EXPECT_EQ(cli_test::count_lines(read_file(cut / "series.csv")), static_cast<int>(steps / 100) + 2);
  // Continued to 0.03 s past the cut, it equals one run of that length.
  const std::string total = fmt::format("{:.17g}", steps * 1e-6 + 0.03);
  const auto rest = cli_test::run({"run", "--resume", cut.string(), "--duration", total, "--no-figures"}, dir.path());
  ASSERT_EQ(rest.code, 0) << rest.err;
  const auto whole = cli_test::run(with(kColumn, {"--duration", total, "--out", (dir / "whole").string()}), dir.path());
  ASSERT_EQ(whole.code, 0) << whole.err;
  expect_same_folder(dir / "whole", cut);
  std::printf("signal %d at step %.0f; resumed to %s s: the same tables\n", sig, steps, total.c_str());
}

TEST(CliResume, SigtermWritesACheckpointAndExits143) { interrupt_then_resume(SIGTERM, 143); }
TEST(CliResume, SigintWritesACheckpointAndExits130) { interrupt_then_resume(SIGINT, 130); }

// Slow (settles a 3D bed: 5 s in Release): left out of the sanitizer run.
TEST(SlowCliResume, BedIn3DSplitAndResumedEqualsOneRunAcrossThreadCounts) {
  ScratchDir dir;
  const std::vector<std::string> bed{"run",
                                     "--scenario",
                                     "bed",
                                     "--dimension",
                                     "3",
                                     "--grains",
                                     "80",
                                     "--width",
                                     "0.05",
                                     "--frequency",
                                     "25",
                                     "--amplitude",
                                     "1e-3",
                                     "--vtk",
                                     "--vtk-interval",
                                     "0.01",
                                     "--no-figures",
                                     "--cache-dir",
                                     (dir / "cache").string()};
  const auto whole = cli_test::run(with(bed, {"--duration", "0.1", "--out", (dir / "whole").string()}), dir.path());
  ASSERT_EQ(whole.code, 0) << whole.err;
  const auto first = cli_test::run(with(bed, {"--duration", "0.043", "--checkpoint-interval", "0.015", "--threads", "1",
                                              "--out", (dir / "split").string()}),
                                   dir.path());
  ASSERT_EQ(first.code, 0) << first.err;
  const auto rest = cli_test::run({"run", "--resume", (dir / "split").string(), "--duration", "0.1", "--threads", "2",
                                   "--no-figures", "--cache-dir", (dir / "cache").string()},
                                  dir.path());
  ASSERT_EQ(rest.code, 0) << rest.err;
  EXPECT_NE(rest.out.find("resumed at step 21500"), std::string::npos) << rest.out;
  expect_same_folder(dir / "whole", dir / "split");
}

// A collision run of 40 impact speeds, SIGINT part way: the finished speeds in
// DIR/checkpoint, exit 130; resumed, the folder equals one uninterrupted run.
TEST(CliResume, CollisionInterruptedAndResumedEqualsOneRun) {
  ScratchDir dir;
  const auto printed = cli_test::run({"scenario", "collision"}, dir.path());
  ASSERT_EQ(printed.code, 0) << printed.err;
  std::string speeds = "speeds_m_s = [";
  for (int i = 0; i < 40; ++i) speeds += fmt::format("{}{:.6g}", i ? ", " : "", 0.01 * std::pow(1.25, i));
  std::string toml;
  for (const std::string& line : cli_test::lines_of(printed.out))
    toml += (line.starts_with("speeds_m_s") ? speeds + "]"
             : line.starts_with("steps_per_contact") ? std::string("steps_per_contact = 200000")
                                                     : line) +
            "\n";
  const fs::path file = dir / "c.toml";
  cli_test::write_file(file, toml);
  const fs::path cut = dir / "cut";
  const pid_t pid = cli_test::spawn({"run", file.string(), "--out", cut.string(), "--no-figures"}, dir / "stdout",
                                    dir / "stderr");
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(cli_test::signal_once_running(cut, pid, SIGINT));
  ASSERT_EQ(cli_test::wait_for(pid), 130) << "the run ended before the signal? " << read_file(dir / "stderr");
  ASSERT_TRUE(fs::exists(cut / "checkpoint")) << read_file(dir / "stderr");
  EXPECT_NE(read_file(dir / "stderr").find("--resume"), std::string::npos) << read_file(dir / "stderr");
  EXPECT_EQ(cli_test::temporary_files(cut), 0);
  const int done = cli_test::count_lines(read_file(cut / "collision.csv")) - 1;
  EXPECT_LT(done, 40);
  EXPECT_TRUE(cli_test::parse_json(read_file(cut / "run.json"))["interrupted"].boolean());
  // A collision has no duration to extend.
  const auto longer = cli_test::run({"run", "--resume", cut.string(), "--duration", "1"}, dir.path());
  EXPECT_EQ(longer.code, 2);
  EXPECT_NE(longer.err.find("--duration: not with a collision run"), std::string::npos) << longer.err;
  const auto rest = cli_test::run({"run", "--resume", cut.string(), "--no-figures"}, dir.path());
  ASSERT_EQ(rest.code, 0) << rest.err;
  EXPECT_NE(rest.err.find(fmt::format("after {} of 40 collisions", done)), std::string::npos) << rest.err;
  EXPECT_FALSE(fs::exists(cut / "checkpoint")) << "a finished run without a schedule keeps none";
  const auto whole = cli_test::run({"run", file.string(), "--out", (dir / "whole").string(), "--no-figures"}, dir.path());
  ASSERT_EQ(whole.code, 0) << whole.err;
  expect_same_folder(dir / "whole", cut, 3);  // collision.csv, collision_theory.csv, scenario.toml
  EXPECT_EQ(cli_test::count_lines(read_file(cut / "collision.csv")), 41);
  EXPECT_FALSE(cli_test::parse_json(read_file(cut / "run.json"))["interrupted"].boolean());
  std::printf("SIGINT after %d of 40 collisions; resumed: the same tables\n", done);
}

// --checkpoint-interval for a collision run: a checkpoint once that much
// simulated time (the collisions' own, added up) has passed, and at the end;
// resuming a finished run rewrites the same table.
TEST(CliResume, CollisionCheckpointScheduleKeepsTheLastOne) {
  ScratchDir dir;
  const auto printed = cli_test::run({"scenario", "collision"}, dir.path());
  ASSERT_EQ(printed.code, 0) << printed.err;
  std::string toml;
  for (const std::string& line : cli_test::lines_of(printed.out))
    toml += (line.starts_with("speeds_m_s") ? std::string("speeds_m_s = [0.05, 0.5, 5]") : line) + "\n";
  cli_test::write_file(dir / "c.toml", toml);
  const fs::path k = dir / "k";
  const auto first = cli_test::run(
      {"run", (dir / "c.toml").string(), "--checkpoint-interval", "1e-12", "--out", k.string(), "--no-figures"},
      dir.path());
  ASSERT_EQ(first.code, 0) << first.err;
  EXPECT_NE(first.out.find("checkpoint after 3 of 3 collisions"), std::string::npos) << first.out;
  ASSERT_TRUE(fs::exists(k / "checkpoint"));
  const std::string table = read_file(k / "collision.csv");
  const auto again = cli_test::run({"run", "--resume", k.string(), "--no-figures"}, dir.path());
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.err.find("after 3 of 3 collisions"), std::string::npos) << again.err;
  EXPECT_EQ(read_file(k / "collision.csv"), table);
}

TEST(CliResume, RefusesWhatDoesNotBelong) {
  ScratchDir dir;
  const fs::path a = dir / "a";
  ASSERT_EQ(cli_test::run(with(kColumn, {"--duration", "0.02", "--checkpoint-interval", "0.01", "--out", a.string()}),
                          dir.path())
                .code,
            0);
  const auto bits_changed = [&](const std::vector<std::string>& extra) {
    return cli_test::run(with({"run", "--resume", a.string(), "--duration", "0.03"}, extra), dir.path());
  };
  const auto amp = bits_changed({"--amplitude", "1e-3"});
  EXPECT_EQ(amp.code, 2);
  EXPECT_NE(amp.err.find("--amplitude: not with --resume"), std::string::npos) << amp.err;
  const auto early = cli_test::run({"run", "--resume", a.string(), "--duration", "0.01"}, dir.path());
  EXPECT_EQ(early.code, 2);
  EXPECT_NE(early.err.find("--duration = 0.01 s"), std::string::npos) << early.err;
  const auto none = cli_test::run({"run", "--resume", (dir / "nowhere").string()}, dir.path());
  EXPECT_EQ(none.code, 2);
  EXPECT_NE(none.err.find("no checkpoint in it"), std::string::npos) << none.err;
  // An edited scenario.toml: not the checkpoint's run.
  std::string toml = read_file(a / "scenario.toml");
  const std::size_t at = toml.find("count = 20");
  ASSERT_NE(at, std::string::npos);
  cli_test::write_file(a / "scenario.toml", toml.replace(at, 10, "count = 21"));
  const auto edited = bits_changed({});
  EXPECT_EQ(edited.code, 2);
  EXPECT_NE(edited.err.find("not the scenario of its checkpoint"), std::string::npos) << edited.err;
  // A damaged checkpoint: one byte flipped.
  cli_test::write_file(a / "scenario.toml", read_file(a / "scenario.toml").replace(at, 10, "count = 20"));
  std::string ck = read_file(a / "checkpoint");
  ck[ck.size() / 2] ^= 0x10;
  cli_test::write_file(a / "checkpoint", ck);
  const auto damaged = bits_changed({});
  EXPECT_EQ(damaged.code, 2);
  EXPECT_NE(damaged.err.find("checksum does not match"), std::string::npos) << damaged.err;
}

}  // namespace
