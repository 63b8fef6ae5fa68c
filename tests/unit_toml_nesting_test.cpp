// The nesting pre-scan of a TOML text (io/toml_nesting.hpp): the depth every
// value has in the document's tree, counted without recursion, through
// strings and comments that hold brackets and dots.
#include <string>

#include <gtest/gtest.h>

#include "shakedem/io/scenario.hpp"
#include "shakedem/io/toml_nesting.hpp"

namespace {

using shakedem::toml_nesting;

int depth(const std::string& text) { return toml_nesting(text).depth; }

TEST(TomlNesting, CountsHeadersKeysInlineTablesAndArrays) {
  EXPECT_EQ(depth(""), 0);
  EXPECT_EQ(depth("a = 1\n"), 1);
  EXPECT_EQ(depth("[s]\na = 1.5\n"), 2);
  EXPECT_EQ(depth("[s]\na = [1.5, 2.5, 3.5]\n"), 3);
  EXPECT_EQ(depth("[s.t]\na.b = {c = [1, {d = 2}]}\n"), 7);
  EXPECT_EQ(depth("[[s.t]]\na = 1\n"), 4);
  EXPECT_EQ(depth("x = {}\ny = {a = {}, b = [[1], [2]]}\n"), 4);
  EXPECT_EQ(depth("x = {}\n[a.a.a]\n"), 3);  // an empty inline table ends where it closes
}

TEST(TomlNesting, StringsAndCommentsDoNotCount) {
  EXPECT_EQ(depth("x = 'a.b.c[[[{{{'\n\"q.q.q\" = \"[[[\"\n"), 1);
  EXPECT_EQ(depth("x = \"\"\"\n[a.a.a.a]\n\"\"\"\ny = 1 # [[[[ a.b.c\n"), 1);
  EXPECT_EQ(depth("x = \"\"\"a\"\"\"\"\n[a.a.a.a]\n"), 4);  // a string may end in quotes
  EXPECT_EQ(depth("x = \"\\\"[[[\"\n"), 1);
  EXPECT_EQ(depth("x = [\n  # [[[[\n  1,\n  [2],\n]\ny = 2\n"), 3);
}

TEST(TomlNesting, TheDeepestLineIsNamed) {
  std::string deep = "[grains]\ncount = 2\n[a";
  for (int k = 1; k < 50000; ++k) deep += ".a";
  deep += "]\n";
  const auto n = toml_nesting(deep);
  EXPECT_EQ(n.depth, 50000);
  EXPECT_EQ(n.line, 3);
}

// Every built-in scenario is far below the bound.
TEST(TomlNesting, TheBuiltInScenariosAreShallow) {
  for (const char* kind : {"column", "bed", "collision"})
    EXPECT_LE(depth(shakedem::to_toml(shakedem::default_scenario_of(kind))), 3) << kind;
  EXPECT_GT(shakedem::kMaxTomlNesting, 3);
}

}  // namespace
