// Inputs whose bounds come before any work (issue 33, classes 4, 5 and 9): a
// scenario nested deeper than toml++'s recursion survives, thread counts no
// machine has, intervals and counts that overflow into "every step" or imply
// decades of work, inputs that are not regular files, and refusals that must
// name what the user typed. Each is exit 2 with one line naming the option or
// key, its value, its unit and what is allowed; nothing crashes, hangs or is
// written.
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "cli_test_support.hpp"

namespace {

using cli_test::ScratchDir;
namespace fs = cli_test::fs;

// `shakedem args...` in `dir` must be refused: exit 2, one line, naming each of `says`.
void expect_refused(const ScratchDir& dir, const std::vector<std::string>& args, const std::vector<std::string>& says) {
  std::string line;
  for (const auto& a : args) line += (a.size() > 60 ? a.substr(0, 60) + "..." : a) + " ";
  SCOPED_TRACE(line);
  const auto r = cli_test::run(args, dir.path());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(cli_test::count_lines(r.err), 1) << r.err;
  EXPECT_EQ(r.err.rfind("shakedem: ", 0), 0u) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  for (const std::string& s : says) EXPECT_NE(r.err.find(s), std::string::npos) << "missing '" << s << "': " << r.err;
  EXPECT_FALSE(fs::exists(dir / "o")) << "an output folder was written";
}

std::string dotted(int depth) {
  std::string s = "a";
  for (int k = 1; k < depth; ++k) s += ".a";
  return s;
}

// Class 4: a table header, a dotted key, an inline table or an array nested
// 50,000 deep (100 kB) crashed toml++ (exit 139); refused before parsing,
// naming the file, the line, the depth and the bound.
TEST(CliBounds, DeepNestingIsRefusedBeforeParsing) {
  ScratchDir dir;
  const std::string f = (dir / "deep.toml").string();
  std::string open, close;
  for (int k = 0; k < 50000; ++k) open += "[", close += "]";
  std::string inline_tables = "x = ";
  for (int k = 0; k < 20000; ++k) inline_tables += "{a = ";
  inline_tables += "1";
  for (int k = 0; k < 20000; ++k) inline_tables += "}";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"[" + dotted(50000) + "]\n", "deep.toml:1: nested 50000 levels deep"},
      {"[grains]\ncount = 2\n" + dotted(50000) + " = 1\n", "deep.toml:3: nested 50001 levels deep"},
      {"[[" + dotted(50000) + "]]\n", "deep.toml:1: nested 50001 levels deep"},
      {"x = " + open + close + "\n", "deep.toml:1: nested 50001 levels deep"},
      {inline_tables + "\n", "deep.toml:1: nested 20001 levels deep"},
      {"[" + dotted(65) + "]\n", "deep.toml:1: nested 65 levels deep"},
  };
  for (const auto& [text, says] : cases) {
    cli_test::write_file(f, text);
    expect_refused(dir, {"onset", f, "--json"}, {says, "at most 64 allowed"});
    expect_refused(dir, {"run", f, "--out", (dir / "o").string()}, {says});
  }
  // 64 levels is a TOML error of another kind (an unknown section), not a nesting one.
  cli_test::write_file(f, "[" + dotted(64) + "]\n");
  expect_refused(dir, {"onset", f, "--json"}, {"[a]: unknown section"});
}

}  // namespace

namespace {

// Runs the program, killed after `seconds` (128 + 9): a hang fails the test
// instead of stalling it.
cli_test::Result run_for_at_most(const ScratchDir& dir, const std::vector<std::string>& args, int seconds) {
  const fs::path out = dir / ".stdout", err = dir / ".stderr";
  const pid_t pid = cli_test::spawn(args, out, err);
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  int status = 0;
  cli_test::Result r;
  for (;;) {
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      break;
    }
    if (std::chrono::steady_clock::now() > end) {
      ::kill(pid, SIGKILL);
      r.code = cli_test::wait_for(pid);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  r.out = cli_test::read_file(out);
  r.err = cli_test::read_file(err);
  return r;
}

void expect_refused_in_time(const ScratchDir& dir, const std::vector<std::string>& args,
                            const std::vector<std::string>& says, int seconds = 20) {
  std::string line;
  for (const auto& a : args) line += a + " ";
  SCOPED_TRACE(line);
  const auto r = run_for_at_most(dir, args, seconds);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(cli_test::count_lines(r.err), 1) << r.err;
  for (const std::string& s : says) EXPECT_NE(r.err.find(s), std::string::npos) << "missing '" << s << "': " << r.err;
  EXPECT_FALSE(fs::exists(dir / "o")) << "an output folder was written";
}

// Class 4: --threads had no upper bound (100000 threads started; 1e9 was exit
// 1 "internal error: std::bad_alloc"); bounded as [integrator] threads is.
TEST(CliBounds, ThreadCountsAreBounded) {
  ScratchDir dir;
  const std::string out = (dir / "o").string();
  for (const char* n : {"100000", "1000000000", "1025", "-1"}) {
    expect_refused_in_time(dir, {"run", "--scenario", "bed", "--threads", n, "--duration", "0.01", "--out", out},
                           {"--threads = ", "must be an integer in [0, 1024] (0: all cores)"});
    expect_refused_in_time(dir, {"onset", "--scenario", "bed", "--threads", n, "--json"},
                           {"--threads = ", "must be an integer in [0, 1024]"});
  }
  expect_refused_in_time(dir, {"run", "--scenario", "bed", "--threads", "1000000000", "--duration", "0.01", "--out",
                               out},
                         {"--threads = 1e+09: must be an integer in [0, 1024]"});
  expect_refused_in_time(dir, {"run", "--scenario", "bed", "--threads", "1e9", "--duration", "0.01", "--out", out},
                         {"--threads = 1e9: must be a whole number"});
  cli_test::write_file(dir / "t.toml", "[integrator]\nthreads = 100000\n");
  expect_refused_in_time(dir, {"run", (dir / "t.toml").string(), "--scenario", "bed", "--out", out},
                         {"integrator.threads = 100000: must be an integer number of threads in [0, 1024]"});
}

}  // namespace
