// Files written whole (base/atomic_file.hpp): the text arrives complete, the
// temporary file has a unique name and is created exclusively, so a file or a
// symbolic link already lying at a temporary-looking name is never written
// through (issue 21, row 6: a link at DIR/index.html.tmp had its target
// overwritten), two writers of one target never share a temporary file (row
// 2: "cannot rename race/onset.csv.tmp"), and nothing is left behind.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "shakedem/base/atomic_file.hpp"

namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("shakedem_atomic_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

int entries(const fs::path& d) {
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(d)) ++n;
  return n;
}

TEST(AtomicFile, WritesTheTextAndLeavesNothingElse) {
  const fs::path d = scratch("text");
  shakedem::write_file_atomically(d / "a.csv", "x,y\n1,2\n");
  shakedem::write_file_atomically(d / "a.csv", "x,y\n3,4\n");  // replaced whole
  EXPECT_EQ(read(d / "a.csv"), "x,y\n3,4\n");
  EXPECT_EQ(entries(d), 1);
}

TEST(AtomicFile, ALinkAtTheOldTemporaryNameIsNotFollowed) {
  const fs::path d = scratch("link");
  const fs::path victim = d / "victim.txt";
  shakedem::write_file_atomically(victim, "keep me");
  fs::create_symlink(victim, d / "index.html.tmp");
  shakedem::write_file_atomically(d / "index.html", "<html></html>");
  EXPECT_EQ(read(victim), "keep me");
  EXPECT_EQ(read(d / "index.html"), "<html></html>");
  EXPECT_TRUE(fs::is_symlink(d / "index.html.tmp"));  // left alone
}

TEST(AtomicFile, TwoWritersOfOneTargetHaveTheirOwnTemporaryFiles) {
  const fs::path d = scratch("two");
  {
    shakedem::TempFile a(d / "onset.csv"), b(d / "onset.csv");
    EXPECT_NE(a.path(), b.path());
    std::fputs("a\n", a.get());
    std::fputs("b\n", b.get());
    a.commit();
    b.commit();  // the second rename replaces the first file whole: no error
  }
  EXPECT_EQ(read(d / "onset.csv"), "b\n");
  EXPECT_EQ(entries(d), 1);
}

TEST(AtomicFile, AnUncommittedTemporaryFileIsRemoved) {
  const fs::path d = scratch("abandon");
  shakedem::write_file_atomically(d / "series.csv", "old\n");
  {
    shakedem::TempFile t(d / "series.csv");
    std::fputs("half a ro", t.get());
  }  // an exception on the way would leave here
  EXPECT_EQ(read(d / "series.csv"), "old\n");
  EXPECT_EQ(entries(d), 1);
}

}  // namespace
