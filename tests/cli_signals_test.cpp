// SIGHUP (a closed terminal or ssh session) is handled as SIGTERM (issue 33,
// class 8): a `run --checkpoint-interval` stopped by it writes its checkpoint and
// the rows so far, leaves no temporary file, and exits 143 as SIGTERM does.
#include <gtest/gtest.h>
#include <signal.h>

#include <string>
#include <vector>

#include "cli_test_support.hpp"

namespace {

namespace fs = std::filesystem;
using cli_test::read_file;
using cli_test::ScratchDir;

// The exit code, checkpoint and rows of a long run stopped by `sig`.
struct Stopped {
  int code = -1;
  bool checkpoint = false;
  int rows = 0;        // data rows of series.csv
  double steps = 0.0;  // run.json's steps
  int temporary = -1;
  std::string err;
};

Stopped stop_run(int sig) {
  ScratchDir dir;
  const fs::path cut = dir / "cut";
  const pid_t pid = cli_test::spawn({"run", "--balls", "20", "--amplitude", "2e-3", "--frequency", "15", "--protocol",
                                     "paper", "--duration", "60", "--checkpoint-interval", "0.01", "--no-figures",
                                     "--out", cut.string()},
                                    dir / "stdout", dir / "stderr");
  Stopped s;
  if (pid <= 0) return s;
  if (!cli_test::signal_once_running(cut, pid, sig)) return s;
  s.code = cli_test::wait_for(pid);
  s.err = read_file(dir / "stderr");
  s.checkpoint = fs::exists(cut / "checkpoint");
  s.rows = cli_test::count_lines(read_file(cut / "series.csv")) - 1;
  if (fs::exists(cut / "run.json")) s.steps = cli_test::parse_json(read_file(cut / "run.json"))["steps"].number();
  s.temporary = cli_test::temporary_files(cut);
  return s;
}

TEST(CliSignals, SighupWritesACheckpointAndTheRowsAsSigtermDoes) {
  const Stopped hup = stop_run(SIGHUP);
  EXPECT_EQ(hup.code, 143) << hup.err;
  EXPECT_TRUE(hup.checkpoint) << hup.err;
  EXPECT_GT(hup.steps, 0.0) << hup.err;
  EXPECT_LT(hup.steps, 6e7) << "the run ended before the signal";
  // One row every 100 steps and the first: as many as the checkpoint's steps say.
  EXPECT_EQ(hup.rows, static_cast<int>(hup.steps / 100) + 1) << hup.err;
  EXPECT_EQ(hup.temporary, 0);
  EXPECT_NE(hup.err.find("--resume"), std::string::npos) << hup.err;
  const Stopped term = stop_run(SIGTERM);
  EXPECT_EQ(hup.code, term.code) << term.err;
}

}  // namespace
