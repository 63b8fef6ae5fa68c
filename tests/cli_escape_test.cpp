// A user's text reaches generated files and messages escaped (issue 33, class 3):
// a scenario path holding a newline and a shell command is a comment in the
// LAMMPS deck (lmp runs no command), a comment in scenario.toml (which reads back),
// and one line of a message; control characters and U+2028 are shown as escapes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

#include "cli_test_support.hpp"

namespace {

namespace fs = std::filesystem;
using cli_test::read_file;
using cli_test::ScratchDir;

const std::string kHostileName = "x\nshell touch PWNED\n#.toml";

// A line that LAMMPS would run as a shell command (leading blanks allowed).
bool has_shell_line(const std::string& deck) {
  for (std::string line : cli_test::lines_of(deck)) {
    line.erase(0, line.find_first_not_of(" \t"));
    if (line.starts_with("shell")) return true;
  }
  return false;
}

// The default column scenario in the file `name` of `dir`.
fs::path hostile_scenario(const ScratchDir& dir, const std::string& name) {
  const auto sc = cli_test::run({"scenario"}, dir.path());
  EXPECT_EQ(sc.code, 0) << sc.err;
  const fs::path file = dir / name;
  cli_test::write_file(file, sc.out);
  return file;
}

bool have_lmp() { return std::system("command -v lmp >/dev/null 2>&1") == 0; }

TEST(CliEscape, DeckOfAPathWithANewlineRunsNoShellCommand) {
  ScratchDir dir;
  const fs::path file = hostile_scenario(dir, kHostileName);
  const fs::path out = dir / "deck";
  const auto r = cli_test::run({"export", "lammps", file.string(), "--frequency", "16", "--out", out.string()},
                               dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string deck = read_file(out / "in.shakedem");
  EXPECT_FALSE(has_shell_line(deck)) << deck.substr(0, 400);
  EXPECT_NE(deck.find("x\\x0ashell touch PWNED\\x0a#.toml"), std::string::npos) << deck.substr(0, 400);
  EXPECT_FALSE(has_shell_line(read_file(out / "README.md")));
  // The stdout report names the folder, not the scenario: still no raw control character.
  EXPECT_EQ(r.out.find('\x1b'), std::string::npos);
  if (!have_lmp()) GTEST_SKIP() << "no lmp: the deck's head was not run";
  // The deck's comment head, up to its first command, run by LAMMPS in the folder.
  std::string head;
  for (const std::string& line : cli_test::lines_of(deck)) {
    if (line.starts_with("units")) break;
    head += line + "\n";
  }
  cli_test::write_file(out / "head.in", head + "print 'shakedem-head: done'\n");
  const std::string cmd = "cd '" + out.string() +
                          "' && OMP_NUM_THREADS=1 OMPI_MCA_plm=isolated lmp -in head.in -log none -echo none -nocite "
                          "> lmp.out 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << read_file(out / "lmp.out");
  EXPECT_NE(read_file(out / "lmp.out").find("shakedem-head: done"), std::string::npos) << read_file(out / "lmp.out");
  EXPECT_FALSE(fs::exists(out / "PWNED")) << "lmp ran the shell command of the path";
}

TEST(CliEscape, ScenarioTomlOfAPathWithANewlineReadsBack) {
  ScratchDir dir;
  const fs::path file = hostile_scenario(dir, kHostileName);
  const fs::path out = dir / "run";
  const auto r = cli_test::run({"run", file.string(), "--duration", "0.002", "--frequency", "16", "--no-figures",
                                "--out", out.string()},
                               dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string toml = read_file(out / "scenario.toml");
  EXPECT_FALSE(has_shell_line(toml)) << toml.substr(0, 300);
  const auto again = cli_test::run({"run", (out / "scenario.toml").string(), "--duration", "0.002", "--frequency",
                                    "16", "--no-figures", "--out", (dir / "again").string()},
                                   dir.path());
  EXPECT_EQ(again.code, 0) << again.err;
}

TEST(CliEscape, MessageQuotesAHostilePathOnOneLine) {
  ScratchDir dir;
  // A missing scenario whose name holds a newline, an escape sequence, DEL, NEL and U+2028.
  const std::string name = (dir / "bad\nline\x1b[2J\x7f\xc2\x85\xe2\x80\xa8.toml").string();
  const auto r = cli_test::run({"run", name, "--out", (dir / "o").string()}, dir.path());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("bad\\x0aline\\x1b[2J\\x7f\\u0085\\u2028.toml"), std::string::npos) << r.err;
  for (const char* raw : {"\x1b", "\x7f", "\xc2\x85", "\xe2\x80\xa8"}) EXPECT_EQ(r.err.find(raw), std::string::npos);
}

}  // namespace
