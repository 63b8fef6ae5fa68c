// `mpirun -np 2 shakedem sweep|states ...` (io/point_pool.hpp): the ranks share
// the points, rank 0 alone writes the folder and prints, and the tables equal
// those of one process. Bad input and a refused folder end every rank (exit 2,
// one message), never a hang. Skipped in a build without MPI (the sanitizer
// preset) or where mpirun is missing.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "cli_test_support.hpp"

namespace {

using cli_test::read_file;
using cli_test::ScratchDir;
namespace fs = cli_test::fs;

// mpirun --oversubscribe -np 2 shakedem ARGS, stdout and stderr captured; killed after
// `limit` (then the code is 128 + SIGKILL): a hang fails the test instead of blocking it.
cli_test::Result mpirun(const std::vector<std::string>& args, const fs::path& scratch,
                        std::chrono::seconds limit = std::chrono::seconds(90)) {
  const fs::path out = scratch / ".mpi_stdout", err = scratch / ".mpi_stderr";
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (!std::freopen(out.c_str(), "w", stdout) || !std::freopen(err.c_str(), "w", stderr)) ::_exit(127);
    ::setpgid(0, 0);
    // As root (CI) OpenMPI wants both; in a container its shared-memory transport needs no ptrace.
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
    ::setenv("OMPI_MCA_btl_vader_single_copy_mechanism", "none", 1);
    // One machine: the isolated launcher, which needs no ssh (a minimal Debian may lack it).
    ::setenv("OMPI_MCA_plm", "isolated", 1);
    std::vector<std::string> all{SHAKEDEM_MPIEXEC, "--oversubscribe", "-np", "2", SHAKEDEM_CLI};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  cli_test::Result r;
  const auto t0 = std::chrono::steady_clock::now();
  int status = 0;
  for (;;) {
    const pid_t w = ::waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    if (std::chrono::steady_clock::now() - t0 > limit) {
      ::kill(-pid, SIGKILL);
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = read_file(out);
  r.err = read_file(err);
  return r;
}

bool have_mpirun() {
  const std::string exe = SHAKEDEM_MPIEXEC;
  return !exe.empty() && ::access(exe.c_str(), X_OK) == 0;
}

#define REQUIRE_MPI() \
  if (!have_mpirun()) GTEST_SKIP() << "built without MPI, or no mpirun"

// Rows of a CSV without the wall_time_s cell, which varies from run to run.
std::vector<std::string> rows_without(const std::string& csv, const std::string& column) {
  const auto lines = cli_test::lines_of(csv);
  std::vector<std::string> out;
  if (lines.empty()) return out;
  const auto header = cli_test::split(lines[0], ',');
  std::size_t skip = header.size();
  for (std::size_t k = 0; k < header.size(); ++k)
    if (header[k] == column) skip = k;
  for (const std::string& line : lines) {
    const auto cells = cli_test::split(line, ',');
    std::string row;
    for (std::size_t c = 0; c < cells.size(); ++c)
      if (c != skip) row += cells[c] + ",";
    out.push_back(row);
  }
  return out;
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

const std::vector<std::string> kSweep{"sweep",   "--balls", "1,2",   "--amplitudes", "1e-3,2e-3", "--protocols",
                                      "ramp",    "--tolerance", "0.5", "--fmin", "8", "--fmax", "20",
                                      "--dt",    "2e-6", "--jobs", "1"};

std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

TEST(CliMpi, SweepOnTwoRanksEqualsOneProcess) {
  REQUIRE_MPI();
  ScratchDir dir;
  const auto one = cli_test::run(with(kSweep, {"--out", (dir / "one").string()}), dir.path());
  ASSERT_EQ(one.code, 0) << one.err;
  const auto two = mpirun(with(kSweep, {"--out", (dir / "two").string()}), dir.path());
  ASSERT_EQ(two.code, 0) << two.err;
  const std::string a = read_file(dir / "one" / "onset.csv"), b = read_file(dir / "two" / "onset.csv");
  EXPECT_EQ(cli_test::count_lines(b), 5) << b;
  EXPECT_EQ(rows_without(a, "wall_time_s"), rows_without(b, "wall_time_s"));
  // Rank 0 alone reports: one progress line per point, one summary.
  EXPECT_EQ(count(two.err, "/4] N = "), 4) << two.err;
  EXPECT_EQ(count(two.out, "4 points (4 computed, 0 reused)"), 1) << two.out;
  // It says what it ran on, once.
  EXPECT_EQ(count(two.err, "shakedem: MPI: 4 points on 2 ranks (2 on this machine), 1 thread per rank (--jobs)"), 1)
      << two.err;
  EXPECT_EQ(count(one.err, "MPI:"), 0) << one.err;
  EXPECT_EQ(cli_test::temporary_files(dir / "two"), 0);
  // A rerun on two ranks reuses every row.
  const auto again = mpirun(with(kSweep, {"--out", (dir / "two").string()}), dir.path());
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.out.find("(0 computed, 4 reused)"), std::string::npos) << again.out;
  EXPECT_EQ(read_file(dir / "two" / "onset.csv"), b);
}

TEST(CliMpi, StatesOnTwoRanksEqualsOneProcess) {
  REQUIRE_MPI();
  ScratchDir dir;
  const std::vector<std::string> states{"states",       "--balls",         "2",   "--frequency", "40",
                                        "--ramp-periods", "2",             "--transient-periods", "4",
                                        "--observe-periods", "8",          "--no-figures", "--gamma", "1:4:1",
                                        "--jobs",       "1"};
  const auto one = cli_test::run(with(states, {"--out", (dir / "one").string()}), dir.path());
  ASSERT_EQ(one.code, 0) << one.err;
  const auto two = mpirun(with(states, {"--out", (dir / "two").string()}), dir.path());
  ASSERT_EQ(two.code, 0) << two.err;
  for (const char* table : {"states.csv", "takeoff.csv"})
    EXPECT_EQ(rows_without(read_file(dir / "one" / table), "wall_time_s"),
              rows_without(read_file(dir / "two" / table), "wall_time_s"))
        << table;
  EXPECT_EQ(cli_test::count_lines(read_file(dir / "two" / "states.csv")), 5);
  EXPECT_EQ(count(two.err, "/4] Gamma = "), 4) << two.err;
  EXPECT_EQ(count(two.err, "shakedem: MPI: 4 points on 2 ranks"), 1) << two.err;
}

TEST(CliMpi, BadInputEndsEveryRankWithOneMessage) {
  REQUIRE_MPI();
  ScratchDir dir;
  const auto r = mpirun({"sweep", "--balls", "2", "--amplitudes", "-1", "--out", (dir / "x").string()}, dir.path());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(count(r.err, "shakedem: --amplitudes = -1 m: must be finite and > 0"), 1) << r.err;
}

TEST(CliMpi, AFolderRefusedOnRankZeroReleasesTheOthers) {
  REQUIRE_MPI();
  ScratchDir dir;
  const auto first = cli_test::run(with(kSweep, {"--out", (dir / "x").string()}), dir.path());
  ASSERT_EQ(first.code, 0) << first.err;
  // Another time step: another scenario. Rank 0 refuses the folder before handing out a
  // point; rank 1 has asked for one and must be let go.
  std::vector<std::string> other = kSweep;
  other[std::find(other.begin(), other.end(), "2e-6") - other.begin()] = "3e-6";
  const auto r = mpirun(with(other, {"--out", (dir / "x").string()}), dir.path(), std::chrono::seconds(60));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(count(r.err, "holds results of a different scenario"), 1) << r.err;
}

}  // namespace
