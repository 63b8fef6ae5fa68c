// The result folder's list (base/result_folder.hpp) through its API: what is
// listed, what a replacing run removes, what is refused, what a killed
// command's temporaries become, and a cache inside a folder left unlisted.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "shakedem/base/atomic_file.hpp"
#include "shakedem/base/result_folder.hpp"

namespace {

namespace fs = std::filesystem;
using namespace shakedem;

const FolderKind kRun{"test run", {"a.csv", "b.csv", "checkpoint", "frames/"}, true};
const FolderKind kGrid{"test grid", {"points.csv"}, false};

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Scratch {
  fs::path dir;
  Scratch() {
    std::string t = (fs::temp_directory_path() / "shakedem_folder_XXXXXX").string();
    dir = ::mkdtemp(t.data());
  }
  ~Scratch() {
    close_result_folders();
    unlock_all_folders();
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

// One command's life in DIR, as the program runs it (a process per command).
void command(const fs::path& out, const FolderKind& kind, const std::vector<std::string>& files,
             FolderOpen how = FolderOpen::fresh, bool force = false) {
  open_result_folder(out, "--out", kind, how, force);
  for (const std::string& f : files) {
    if (fs::path(f).has_parent_path()) make_subfolder(out, fs::path(f).parent_path().string(), "--out");
    write_file_atomically(out / f, f + "\n");
  }
  if (kind.replaces) remove_earlier_outputs(out);
  finish_result_folder(out);
  close_result_folders();
  unlock_all_folders();
}

TEST(ResultFolder, AReplacingRunRemovesOnlyWhatTheEarlierOneListed) {
  Scratch s;
  const fs::path out = s.dir / "r";
  command(out, kRun, {"a.csv", "b.csv", "frames/f1.vtp", "frames/f2.vtp"});
  std::ofstream(out / "notes.txt") << "mine\n";
  std::ofstream(out / "frames" / "mine.txt") << "mine\n";
  command(out, kRun, {"a.csv"});
  EXPECT_TRUE(fs::exists(out / "a.csv"));
  EXPECT_FALSE(fs::exists(out / "b.csv"));
  EXPECT_FALSE(fs::exists(out / "frames" / "f1.vtp"));
  EXPECT_EQ(read(out / "notes.txt"), "mine\n");
  EXPECT_EQ(read(out / "frames" / "mine.txt"), "mine\n");
  const std::string list = read(out / kManifestName);
  EXPECT_NE(list.find("kind test run\nstate finished\n"), std::string::npos) << list;
  EXPECT_NE(list.find("file a.csv\n"), std::string::npos) << list;
  EXPECT_EQ(list.find("b.csv"), std::string::npos) << list;
}

TEST(ResultFolder, TheUsersFilesAreRefusedNotOverwritten) {
  Scratch s;
  const fs::path out = s.dir / "u";
  fs::create_directories(out);
  std::ofstream(out / "a.csv") << "mine\n";
  EXPECT_THROW(open_result_folder(out, "--out", kRun), ParameterError);
  EXPECT_EQ(read(out / "a.csv"), "mine\n");
  // A file the user puts there after the folder opened: refused at its write.
  fs::remove(out / "a.csv");
  open_result_folder(out, "--out", kRun);
  std::ofstream(out / "b.csv") << "mine\n";
  EXPECT_THROW(write_file_atomically(out / "b.csv", "theirs\n"), OutputError);
  EXPECT_EQ(read(out / "b.csv"), "mine\n");
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_FALSE(e.path().filename().string().ends_with(".tmp")) << e.path();
}

TEST(ResultFolder, AnotherKindIsRefusedAndForceRemovesItsFiles) {
  Scratch s;
  const fs::path out = s.dir / "k";
  command(out, kGrid, {"points.csv"});
  EXPECT_THROW(open_result_folder(out, "--out", kRun), ParameterError);
  EXPECT_TRUE(fs::exists(out / "points.csv"));
  command(out, kRun, {"a.csv"}, FolderOpen::fresh, true);
  EXPECT_FALSE(fs::exists(out / "points.csv"));
  EXPECT_TRUE(fs::exists(out / "a.csv"));
}

TEST(ResultFolder, AnUnfinishedRunIsRefusedUnlessResumedOrForced) {
  Scratch s;
  const fs::path out = s.dir / "c";
  open_result_folder(out, "--out", kRun);
  write_file_atomically(out / "checkpoint", "state\n");  // then the process dies: no finish
  close_result_folders();
  unlock_all_folders();
  EXPECT_THROW(open_result_folder(out, "--out", kRun), ParameterError);
  EXPECT_EQ(read(out / "checkpoint"), "state\n");
  EXPECT_NO_THROW(command(out, kRun, {"a.csv"}, FolderOpen::resume));
  EXPECT_EQ(read(out / "checkpoint"), "state\n");  // a resumed run's own
  EXPECT_THROW(open_result_folder(s.dir / "none", "--resume", kRun, FolderOpen::resume), ParameterError);
}

TEST(ResultFolder, ACacheInsideAFolderIsNotListed) {
  Scratch s;
  const fs::path out = s.dir / "o";
  open_result_folder(out, "--out", kRun);
  make_output_dir(out / "cache", "--cache-dir");
  exempt_from_lists(out / "cache");
  write_file_atomically(out / "cache" / "bed.ckpt", "bed\n");
  EXPECT_EQ(read(out / kManifestName).find("cache"), std::string::npos);
  EXPECT_THROW(make_output_dir("", "--out"), ParameterError);
}

TEST(ResultFolder, APrivateFolderGoesWithItsFiles) {
  Scratch s;
  const fs::path out = s.dir / "p";
  open_result_folder(out, "--out", kRun);
  fs::path made;
  {
    const PrivateFolder tmp(out, ".figures");
    made = tmp.path();
    std::ofstream(tmp.path() / "a.csv") << "drawn\n";
    publish_file(tmp.path() / "a.csv", out / "a.csv");
  }
  EXPECT_FALSE(fs::exists(made));
  EXPECT_EQ(read(out / "a.csv"), "drawn\n");
  EXPECT_NE(read(out / kManifestName).find("file a.csv\n"), std::string::npos);
}

}  // namespace
