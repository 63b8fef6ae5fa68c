// Result folders that cannot be corrupted (issue 21, rows 2 and 6): one writer
// per folder, refused while another holds it and free again once the holder is
// gone, however it ended; no symbolic link inside a folder is followed for writing.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "cli_test_support.hpp"

namespace {

namespace fs = std::filesystem;
using cli_test::read_file;
using cli_test::ScratchDir;

const std::vector<std::string> kLongColumn{"run", "--balls",    "20",  "--amplitude",  "2e-3", "--frequency",
                                           "15",  "--duration", "120", "--no-figures", "--out"};

// Starts a long column run into `out` and waits until it holds the folder.
pid_t start_holder(const ScratchDir& dir, const fs::path& out) {
  std::vector<std::string> args = kLongColumn;
  args.push_back(out.string());
  const pid_t pid = cli_test::spawn(args, dir / "holder.out", dir / "holder.err");
  const auto t0 = std::chrono::steady_clock::now();
  while (read_file(out / ".shakedem.lock").find("pid") == std::string::npos) {
    if (std::chrono::steady_clock::now() - t0 > std::chrono::seconds(30)) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return pid;
}

TEST(CliFolders, ASecondWriterIsRefusedNamingTheHolder) {
  ScratchDir dir;
  const fs::path out = dir / "shared";
  const pid_t pid = start_holder(dir, out);
  ASSERT_GT(pid, 0);
  // Another run, and a sweep, into the same folder while the first runs.
  std::vector<std::string> second = kLongColumn;
  second.push_back(out.string());
  const auto run = cli_test::run(second, dir.path());
  const auto sweep = cli_test::run(
      {"sweep", "--balls", "2", "--amplitudes", "1e-3", "--protocols", "paper", "--out", out.string()}, dir.path());
  const auto plot = cli_test::run({"plot", out.string()}, dir.path());
  // The refused ones leave the holder's lock where it is.
  EXPECT_NE(read_file(out / ".shakedem.lock").find("pid " + std::to_string(pid)), std::string::npos);
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  EXPECT_EQ(cli_test::wait_for(pid), 128 + SIGKILL);
  for (const auto* r : {&run, &sweep, &plot}) {
    EXPECT_EQ(r->code, 2) << r->err;
    EXPECT_NE(r->err.find("another shakedem is writing there (pid " + std::to_string(pid)), std::string::npos)
        << r->err;
    EXPECT_NE(r->err.find("run --balls 20"), std::string::npos) << r->err;  // the holder's command line
    EXPECT_EQ(cli_test::count_lines(r->err), 1) << r->err;
  }
  // Killed, the holder left no lock behind: the folder is free.
  const auto after = cli_test::run({"run", "--balls", "2", "--amplitude", "1e-3", "--frequency", "20", "--duration",
                                    "0.01", "--no-figures", "--out", out.string()},
                                   dir.path());
  EXPECT_EQ(after.code, 0) << after.err;
  EXPECT_FALSE(fs::exists(out / ".shakedem.lock")) << "a clean exit removes its lock";
}

// The lock file goes with the command that held it, however it ended: refused
// (exit 2), stopped (exit 3), interrupted (130).
TEST(CliFolders, NoLockStaysAfterAnExit) {
  ScratchDir dir;
  const fs::path out = dir / "ends";
  fs::create_directories(out);
  cli_test::write_file(out / "series.csv", "the user's\n");
  const auto refused = cli_test::run({"run", "--balls", "2", "--amplitude", "1e-3", "--frequency", "20",
                                      "--duration", "0.01", "--no-figures", "--out", out.string()},
                                     dir.path());
  EXPECT_EQ(refused.code, 2) << refused.err;
  EXPECT_FALSE(fs::exists(out / ".shakedem.lock"));
  fs::remove(out / "series.csv");
  const auto stopped = cli_test::run({"run", "--balls", "7", "--amplitude", "40", "--frequency", "20",
                                      "--ramp-time", "0.0125", "--duration", "0.02", "--no-figures", "--out",
                                      out.string()},
                                     dir.path());
  EXPECT_EQ(stopped.code, 3) << stopped.err;
  EXPECT_FALSE(fs::exists(out / ".shakedem.lock"));
  std::vector<std::string> args = kLongColumn;
  args.push_back(out.string());
  args.push_back("--force");
  const pid_t pid = cli_test::spawn(args, dir / "int.out", dir / "int.err");
  ASSERT_TRUE(cli_test::signal_once_running(out, pid, SIGINT));
  EXPECT_EQ(cli_test::wait_for(pid), 130) << read_file(dir / "int.err");
  EXPECT_TRUE(fs::exists(out / "checkpoint"));
  EXPECT_FALSE(fs::exists(out / ".shakedem.lock"));
}

TEST(CliFolders, TwoSweepsStartedTogetherLoseNoRow) {
  ScratchDir dir;
  const fs::path out = dir / "race";
  const auto sweep = [&](const std::string& amplitudes, const std::string& tag) {
    return cli_test::spawn({"sweep", "--balls", "2", "--amplitudes", amplitudes, "--protocols", "paper", "--jobs", "1",
                            "--out", out.string()},
                           dir / (tag + ".out"), dir / (tag + ".err"));
  };
  const pid_t a = sweep("1e-3,1.5e-3,2e-3", "a");
  const pid_t b = sweep("3e-3,4e-3", "b");
  const int ca = cli_test::wait_for(a), cb = cli_test::wait_for(b);
  // One of them may be refused (exit 2, naming the other); whichever ran keeps all its rows.
  EXPECT_TRUE((ca == 0 && cb == 0) || (ca == 0 && cb == 2) || (ca == 2 && cb == 0)) << ca << " " << cb;
  const int rows = cli_test::count_lines(read_file(out / "onset.csv")) - 1;
  if (ca == 0 && cb == 0) {  // one finished before the other started
    EXPECT_GE(rows, 2) << read_file(out / "onset.csv");
  } else {
    EXPECT_EQ(rows, ca == 0 ? 3 : 2) << read_file(out / "onset.csv");
  }
  for (const auto& [code, tag] : {std::pair{ca, "a"}, std::pair{cb, "b"}}) {
    if (code == 2) {
      EXPECT_NE(read_file(dir / (std::string(tag) + ".err")).find("another shakedem"), std::string::npos);
    }
  }
  EXPECT_EQ(cli_test::temporary_files(out), 0);
}

TEST(CliFolders, NoLinkInsideAFolderIsFollowed) {
  ScratchDir dir;
  const fs::path out = dir / "col";
  ASSERT_EQ(cli_test::run({"run", "--balls", "2", "--amplitude", "1e-3", "--frequency", "20", "--duration", "0.01",
                           "--vtk", "--vtk-interval", "0.005", "--no-figures", "--out", out.string()},
                          dir.path())
                .code,
            0);
  const fs::path victim = dir / "victim.txt";
  cli_test::write_file(victim, "keep me\n");
  // A link at what was once a figure's temporary name: gnuplot draws into a private
  // folder now; the link is the user's, left as it is, and its target untouched.
  fs::create_symlink(victim, out / "run_heights.png.tmp");
  const auto drawn = cli_test::run({"plot", out.string()}, dir.path());
  EXPECT_NE(drawn.code, 2) << drawn.err;  // 0, or 4 without gnuplot
  EXPECT_EQ(read_file(victim), "keep me\n");
  EXPECT_TRUE(fs::is_symlink(out / "run_heights.png.tmp"));
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_FALSE(e.path().filename().string().starts_with(".figures.")) << "gnuplot's private folder is left";
  // A link in place of DIR/plots, or of the ParaView folder: refused.
  fs::remove_all(out / "plots");
  fs::create_directory(dir / "elsewhere");
  fs::create_directory_symlink(dir / "elsewhere", out / "plots");
  const auto plots = cli_test::run({"plot", out.string()}, dir.path());
  EXPECT_EQ(plots.code, 2) << plots.err;
  EXPECT_NE(plots.err.find("plots is a symbolic link"), std::string::npos) << plots.err;
  EXPECT_TRUE(fs::is_empty(dir / "elsewhere"));
  fs::remove(out / "plots");
  fs::remove_all(out / "column");
  fs::create_directory_symlink(dir / "elsewhere", out / "column");
  const auto vtk = cli_test::run({"run", "--balls", "2", "--amplitude", "1e-3", "--frequency", "20", "--duration",
                                  "0.01", "--vtk", "--vtk-interval", "0.005", "--no-figures", "--out", out.string()},
                                 dir.path());
  EXPECT_EQ(vtk.code, 2) << vtk.err;
  EXPECT_NE(vtk.err.find("column is a symbolic link"), std::string::npos) << vtk.err;
  EXPECT_TRUE(fs::is_empty(dir / "elsewhere"));
}

// Issue 21, row 10: a run that fails leaves the folder's earlier run as it
// was (scenario.toml is written with the tables, not before the run).
TEST(CliFolders, AFailedRunLeavesTheEarlierRunAsItWas) {
  ScratchDir dir;
  const fs::path out = dir / "mix";
  ASSERT_EQ(cli_test::run({"run", "--balls", "2", "--amplitude", "1e-3", "--frequency", "20", "--duration", "0.01",
                           "--no-figures", "--out", out.string()},
                          dir.path())
                .code,
            0);
  std::vector<std::string> before;
  for (const char* f : {"scenario.toml", "series.csv", "frames.csv", "run.json"}) before.push_back(read_file(out / f));
  // A plate of 40 m at 20 Hz, ramped over a quarter period (its peak speed, 5 km/s, just
  // under the grains' speed of sound): the grains pass through each other, exit 3.
  const auto bad = cli_test::run({"run", "--balls", "7", "--amplitude", "40", "--frequency", "20", "--ramp-time",
                                  "0.0125", "--duration", "0.02", "--no-figures", "--out", out.string()},
                                 dir.path());
  EXPECT_EQ(bad.code, 3) << bad.err;
  std::size_t k = 0;
  for (const char* f : {"scenario.toml", "series.csv", "frames.csv", "run.json"})
    EXPECT_TRUE(read_file(out / f) == before[k++]) << f << " changed";
  EXPECT_EQ(cli_test::temporary_files(out), 0);
}

// A second run that succeeds leaves nothing of the first one behind (issue
// 21, row 10): a column run with ParaView frames, a checkpoint and figures,
// then one without them; a bed run into the same folder is refused (another
// kind of result) and, with --force, replaces it.
TEST(CliFolders, ASecondRunLeavesNothingOfTheFirst) {
  ScratchDir dir;
  const fs::path out = dir / "mix";
  const auto first = cli_test::run({"run", "--balls", "2", "--amplitude", "1e-3", "--frequency", "20", "--duration",
                                    "0.01", "--vtk", "--vtk-interval", "0.005", "--checkpoint-interval", "0.005",
                                    "--out", out.string()},
                                   dir.path());
  ASSERT_TRUE(first.code == 0 || first.code == 4) << first.err;  // 4: no gnuplot here, the tables kept
  ASSERT_TRUE(fs::exists(out / "column.pvd") && fs::is_directory(out / "column") && fs::exists(out / "checkpoint"));
  cli_test::write_file(out / "snapshots.png", "a figure of the first run");  // as gnuplot would have drawn
  cli_test::write_file(out / "notes.txt", "the user's own file\n");
  const auto second = cli_test::run({"run", "--balls", "3", "--amplitude", "1e-3", "--frequency", "20", "--duration",
                                     "0.01", "--no-figures", "--out", out.string()},
                                    dir.path());
  ASSERT_EQ(second.code, 0) << second.err;
  for (const char* stale : {"column.pvd", "column", "checkpoint", "snapshots.png", "plots"})
    EXPECT_FALSE(fs::exists(out / stale)) << stale << " of the first run is still there";
  EXPECT_NE(read_file(out / "run.json").find("\"balls\": 3"), std::string::npos) << read_file(out / "run.json");
  EXPECT_EQ(read_file(out / "notes.txt"), "the user's own file\n") << "only the program's own outputs are removed";
  std::vector<std::string> bed_run{"run",        "--scenario",  "bed",  "--grains",  "20",
                                   "--frequency", "20",         "--duration", "0.02", "--no-figures",
                                   "--cache-dir", (dir / "cache").string(), "--out", out.string()};
  const auto refused = cli_test::run(bed_run, dir.path());
  EXPECT_EQ(refused.code, 2) << refused.err;
  EXPECT_NE(refused.err.find("holds the results of a column run"), std::string::npos) << refused.err;
  bed_run.push_back("--force");
  const auto bed = cli_test::run(bed_run, dir.path());
  ASSERT_EQ(bed.code, 0) << bed.err;
  for (const char* stale : {"series.csv", "frames.csv"}) EXPECT_FALSE(fs::exists(out / stale)) << stale;
  EXPECT_EQ(read_file(out / "index.html").find("series.csv"), std::string::npos) << "the report is the bed's";
  EXPECT_TRUE(fs::exists(out / "bed.csv"));
  EXPECT_EQ(cli_test::temporary_files(out), 0);
}

}  // namespace
