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
