// Every option the documentation names exists: each `--flag` in a backticked
// span or a code block of README.md and docs/*.md, and in the README that
// `export lammps` writes, is in the --help of the command the span names
// (`shakedem run ... --gamma 2`), or, in a span that is a flag alone
// (`--vtk`), in some command's --help. Spans of other programs (cmake,
// python3 -m nbconvert, mpirun's own flags before `shakedem`) are not checked.
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_test_support.hpp"

namespace {

namespace fs = cli_test::fs;
using cli_test::ScratchDir;

const std::vector<std::string> kCommands{"collide", "calibrate", "onset", "run",  "sweep",
                                         "states",  "export",    "reproduce", "plot", "scenario"};

std::set<std::string> flags_in(const std::string& text) {
  static const std::regex flag(R"re((^|[^\w-])(--[a-z][a-z0-9-]*))re");
  std::set<std::string> out;
  for (std::sregex_iterator it(text.begin(), text.end(), flag), end; it != end; ++it) out.insert((*it)[2].str());
  return out;
}

// command -> the flags its --help lists.
std::map<std::string, std::set<std::string>> help_flags(const ScratchDir& d) {
  std::map<std::string, std::set<std::string>> out;
  for (const std::string& c : kCommands) {
    const auto r = cli_test::run(c == "export" ? std::vector<std::string>{"export", "lammps", "--help"}
                                               : std::vector<std::string>{c, "--help"},
                                 d.path());
    EXPECT_EQ(r.code, 0) << c << ": " << r.err;
    out[c] = flags_in(r.out);
    out[c].insert("--help");
  }
  return out;
}

// The spans of a Markdown text: `inline code` and each line of a fenced block.
std::vector<std::string> spans_of(const std::string& md) {
  std::vector<std::string> out;
  bool fenced = false;
  for (const std::string& line : cli_test::lines_of(md)) {
    if (line.rfind("```", 0) == 0) {
      fenced = !fenced;
      continue;
    }
    if (fenced) {
      out.push_back(line);
      continue;
    }
    static const std::regex code("`([^`]+)`");
    for (std::sregex_iterator it(line.begin(), line.end(), code), end; it != end; ++it) out.push_back((*it)[1].str());
  }
  return out;
}

// What `file` names that no --help has: "file: `span`: --flag (command)" each.
std::vector<std::string> unknown_flags(const std::string& file, const std::string& md,
                                       const std::map<std::string, std::set<std::string>>& help) {
  std::set<std::string> any;
  for (const auto& [c, f] : help) any.insert(f.begin(), f.end());
  static const std::regex named(R"re(\bshakedem (\w+)\b(.*))re");
  std::vector<std::string> out;
  for (const std::string& span : spans_of(md)) {
    std::smatch m;
    if (std::regex_search(span, m, named) && help.count(m[1].str())) {
      for (const std::string& f : flags_in(m[2].str()))
        if (!help.at(m[1].str()).count(f)) out.push_back(file + ": `" + span + "`: " + f + " (" + m[1].str() + ")");
    } else if (span.rfind("--", 0) == 0) {
      for (const std::string& f : flags_in(span))
        if (!any.count(f)) out.push_back(file + ": `" + span + "`: " + f);
    }
  }
  return out;
}

TEST(CliDocumentedOptions, EveryFlagTheDocsNameExists) {
  ScratchDir d;
  const auto help = help_flags(d);
  ASSERT_TRUE(help.at("run").count("--gamma") && help.at("run").count("--integrator"));
  std::vector<fs::path> docs{fs::path(SHAKEDEM_SOURCE_DIR) / "README.md"};
  for (const auto& e : fs::directory_iterator(fs::path(SHAKEDEM_SOURCE_DIR) / "docs"))
    if (e.path().extension() == ".md") docs.push_back(e.path());
  std::vector<std::string> unknown;
  for (const fs::path& p : docs) {
    const auto more = unknown_flags(p.filename().string(), cli_test::read_file(p), help);
    unknown.insert(unknown.end(), more.begin(), more.end());
  }
  for (const std::string& u : unknown) ADD_FAILURE() << "not an option: " << u;
  // The checker itself: a flag no command has is found.
  EXPECT_EQ(unknown_flags("t", "`shakedem run --no-such-flag 1` and `--vtk`", help).size(), 1u);
  EXPECT_EQ(unknown_flags("t", "`shakedem collide --vtk`", help).size(), 1u);
}

TEST(CliDocumentedOptions, TheLammpsExportsReadmeNamesOptionsThatExist) {
  ScratchDir d;
  const auto help = help_flags(d);
  const auto r = cli_test::run({"export", "lammps", "--frequency", "16", "--out", (d / "deck").string()}, d.path());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string readme = cli_test::read_file(d / "deck" / "README.md");
  ASSERT_NE(readme.find("--integrator velocity_verlet"), std::string::npos) << readme;
  for (const std::string& u : unknown_flags("README.md of export lammps", readme, help))
    ADD_FAILURE() << "not an option: " << u;
}

}  // namespace
