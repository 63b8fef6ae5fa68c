// A result folder knows what it holds (issue 33, classes 1, 2 and 7): a
// command removes only files its own earlier run listed in DIR/.shakedem-files,
// never overwrites the user's files, refuses a folder holding another kind of
// result or an unfinished run (unless --force, which says what it removes), and
// a resumed run is the one run it continues (its snapshots, its frames, its cache).
#include <gtest/gtest.h>
#include <signal.h>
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

std::vector<std::string> column_run(const fs::path& out, const std::string& duration = "0.01") {
  return {"run", "--balls", "2", "--amplitude", "1e-3", "--frequency", "16", "--duration", duration, "--no-figures",
          "--out", out.string()};
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// The test's working folder for a scope: the program started in it inherits it ("--out .").
class InFolder {
 public:
  explicit InFolder(const fs::path& dir) : before_(fs::current_path()) { fs::current_path(dir); }
  ~InFolder() { fs::current_path(before_); }
  InFolder(const InFolder&) = delete;
  InFolder& operator=(const InFolder&) = delete;

 private:
  fs::path before_;
};

// Class 1: the case. A run into "." of a folder holding the user's own
// bed/ and column/ folders refuses it and leaves every file as it was.
TEST(CliResultFolder, TheUsersFoldersAreNeverRemoved) {
  ScratchDir dir;
  const fs::path d = dir / "D";
  fs::create_directories(d / "bed");
  fs::create_directories(d / "column");
  cli_test::write_file(d / "bed" / "a.txt", "mine\n");
  cli_test::write_file(d / "column" / "b.txt", "mine too\n");
  cli_test::write_file(d / "series.csv", "my own table\n");
  const InFolder in_d(d);
  const auto r = cli_test::run(column_run("."), d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(has(r.err, "not written there by shakedem")) << r.err;
  EXPECT_TRUE(has(r.err, "column")) << r.err;
  EXPECT_TRUE(has(r.err, "series.csv")) << r.err;
  EXPECT_EQ(cli_test::count_lines(r.err), 1) << r.err;
  EXPECT_EQ(read_file(d / "bed" / "a.txt"), "mine\n");
  EXPECT_EQ(read_file(d / "column" / "b.txt"), "mine too\n");
  EXPECT_EQ(read_file(d / "series.csv"), "my own table\n");
  // --force does not touch them either: they are not shakedem's.
  std::vector<std::string> forced = column_run(".");
  forced.push_back("--force");
  EXPECT_EQ(cli_test::run(forced, d).code, 2);
  EXPECT_EQ(read_file(d / "series.csv"), "my own table\n");
  EXPECT_EQ(read_file(d / "bed" / "a.txt"), "mine\n");
  // Files of other names beside a run's are kept through a run and a second one.
  const fs::path e = dir / "E";
  fs::create_directories(e / "bed");
  cli_test::write_file(e / "bed" / "a.txt", "mine\n");
  cli_test::write_file(e / "notes.txt", "notes\n");
  const InFolder in_e(e);
  for (const char* duration : {"0.01", "0.02"}) {
    std::vector<std::string> args = column_run(".", duration);
    args.push_back("--vtk");
    const auto ok = cli_test::run(args, e);
    ASSERT_EQ(ok.code, 0) << ok.err;  // bed/ is not a name a column run writes
  }
  EXPECT_EQ(read_file(e / "bed" / "a.txt"), "mine\n");
  EXPECT_EQ(read_file(e / "notes.txt"), "notes\n");
  EXPECT_TRUE(fs::exists(e / "column.pvd"));
}

// Class 1, the user's file inside the program's own folder: kept when the
// folder's listed files go.
TEST(CliResultFolder, AUsersFileInsideTheProgramsFolderStays) {
  ScratchDir dir;
  const fs::path out = dir / "run";
  std::vector<std::string> vtk = column_run(out);
  vtk.push_back("--vtk");
  ASSERT_EQ(cli_test::run(vtk, dir.path()).code, 0);
  ASSERT_TRUE(fs::is_directory(out / "column"));
  cli_test::write_file(out / "column" / "my_notes.txt", "mine\n");
  const auto plain = cli_test::run(column_run(out), dir.path());  // no ParaView frames now
  ASSERT_EQ(plain.code, 0) << plain.err;
  EXPECT_FALSE(fs::exists(out / "column.pvd"));
  EXPECT_EQ(read_file(out / "column" / "my_notes.txt"), "mine\n");
  for (const auto& e : fs::directory_iterator(out / "column"))
    EXPECT_EQ(e.path().filename(), "my_notes.txt") << "a frame of the first run is left";
  // A file shakedem would write, put there by the user after the run: refused, kept.
  fs::remove(out / "frames.csv");
  cli_test::write_file(out / "frames.csv", "the user's frames\n");
  const auto again = cli_test::run(column_run(out), dir.path());
  EXPECT_EQ(again.code, 2) << again.err;
  EXPECT_EQ(read_file(out / "frames.csv"), "the user's frames\n");
}

// Class 2: a sweep's folder is refused by run, collide and states, its
// scenario.toml untouched, and the sweep still reuses its points; --force
// removes exactly the sweep's listed files and says so.
TEST(CliResultFolder, AnotherKindsFolderIsRefused) {
  ScratchDir dir;
  const fs::path w = dir / "W";
  const std::vector<std::string> sweep{"sweep",       "--balls", "2",     "--amplitudes", "1e-3",
                                       "--protocols", "paper",   "--no-figures", "--out", w.string()};
  ASSERT_EQ(cli_test::run(sweep, dir.path()).code, 0);
  const std::string scenario = read_file(w / "scenario.toml"), table = read_file(w / "onset.csv");
  const auto run = cli_test::run(column_run(w), dir.path());
  const auto collide = cli_test::run({"collide", "--speed", "0.1", "--no-figures", "--out", w.string()}, dir.path());
  const auto states = cli_test::run({"states", "--gamma", "2", "--frequency", "20", "--balls", "2",
                                     "--observe-periods", "8", "--no-figures", "--out", w.string()},
                                    dir.path());
  for (const auto* r : {&run, &collide, &states}) {
    EXPECT_EQ(r->code, 2) << r->err;
    EXPECT_TRUE(has(r->err, "holds the results of a sweep")) << r->err;
    EXPECT_TRUE(has(r->err, "--force")) << r->err;
    EXPECT_EQ(cli_test::count_lines(r->err), 1) << r->err;
  }
  EXPECT_EQ(read_file(w / "scenario.toml"), scenario);
  EXPECT_EQ(read_file(w / "onset.csv"), table);
  const auto rerun = cli_test::run(sweep, dir.path());
  EXPECT_EQ(rerun.code, 0) << rerun.err;
  EXPECT_TRUE(has(rerun.out, "1 reused")) << rerun.out;
  cli_test::write_file(w / "notes.txt", "mine\n");
  std::vector<std::string> forced = column_run(w);
  forced.push_back("--force");
  const auto force = cli_test::run(forced, dir.path());
  ASSERT_EQ(force.code, 0) << force.err;
  // scenario.toml, onset.csv, onset.json, README.md, index.html.
  EXPECT_TRUE(has(force.err, "--force: removing the 5 files of the sweep")) << force.err;
  EXPECT_FALSE(fs::exists(w / "README.md"));
  EXPECT_FALSE(fs::exists(w / "onset.csv"));
  EXPECT_FALSE(fs::exists(w / "onset.json"));
  EXPECT_TRUE(fs::exists(w / "series.csv"));
  EXPECT_EQ(read_file(w / "notes.txt"), "mine\n");
}

// Class 2: a run over a folder whose run was interrupted keeps its checkpoint:
// refused with what to do; --resume continues it; --force starts again.
TEST(CliResultFolder, AnUnfinishedRunIsNotStartedAgainByAccident) {
  ScratchDir dir;
  const fs::path out = dir / "long";
  std::vector<std::string> args{"run", "--balls", "20", "--amplitude", "2e-3", "--frequency", "15", "--duration",
                                "60",  "--checkpoint-interval", "0.01", "--no-figures", "--out", out.string()};
  const pid_t pid = cli_test::spawn(args, dir / "first.out", dir / "first.err");
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(out / "checkpoint") && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  cli_test::wait_for(pid);
  ASSERT_TRUE(fs::exists(out / "checkpoint"));
  const std::string checkpoint = read_file(out / "checkpoint");
  const auto again = cli_test::run(args, dir.path());
  EXPECT_EQ(again.code, 2) << again.err;
  EXPECT_TRUE(has(again.err, "holds an unfinished column run")) << again.err;
  EXPECT_TRUE(has(again.err, "run --resume")) << again.err;
  EXPECT_TRUE(read_file(out / "checkpoint") == checkpoint) << "the checkpoint changed";
  args[8] = "0.05";  // a short run from t = 0
  args.push_back("--force");
  const auto forced = cli_test::run(args, dir.path());
  ASSERT_EQ(forced.code, 0) << forced.err;
  EXPECT_TRUE(has(forced.err, "removing the unfinished run's checkpoint")) << forced.err;
  EXPECT_FALSE(has(forced.out, "resumed")) << forced.out;
}

// Class 7: a run to T/2 resumed to T gives the frames.csv of one run to T
// (the default snapshots are those of the run's duration); a deleted ParaView
// frame of the first part is noticed.
TEST(CliResultFolder, AResumedRunIsTheOneRun) {
  ScratchDir dir;
  const fs::path one = dir / "one", two = dir / "two";
  const auto whole = cli_test::run({"run", "--balls", "2", "--amplitude", "1e-3", "--frequency", "16", "--duration",
                                    "0.4", "--vtk", "--vtk-interval", "0.1", "--no-figures", "--out", one.string()},
                                   dir.path());
  ASSERT_EQ(whole.code, 0) << whole.err;
  const auto half = cli_test::run({"run", "--balls", "2", "--amplitude", "1e-3", "--frequency", "16", "--duration",
                                   "0.2", "--vtk", "--vtk-interval", "0.1", "--checkpoint-interval", "0.1",
                                   "--no-figures", "--out", two.string()},
                                  dir.path());
  ASSERT_EQ(half.code, 0) << half.err;
  const fs::path copy = dir / "copy";
  fs::copy(two, copy, fs::copy_options::recursive);
  const auto rest = cli_test::run({"run", "--resume", two.string(), "--duration", "0.4", "--no-figures"}, dir.path());
  ASSERT_EQ(rest.code, 0) << rest.err;
  EXPECT_TRUE(read_file(two / "frames.csv") == read_file(one / "frames.csv")) << "frames.csv differs from one run's";
  EXPECT_EQ(cli_test::count_lines(read_file(two / "frames.csv")), cli_test::count_lines(read_file(one / "frames.csv")));
  EXPECT_TRUE(read_file(two / "series.csv") == read_file(one / "series.csv"));
  EXPECT_TRUE(read_file(two / "column.pvd") == read_file(one / "column.pvd"));
  // The copy, a frame of its first part deleted: refused, naming it.
  fs::remove(copy / "column" / "grains_000001.vtp");
  const auto broken = cli_test::run({"run", "--resume", copy.string(), "--duration", "0.4", "--no-figures"}, dir.path());
  EXPECT_EQ(broken.code, 2) << broken.err;
  EXPECT_TRUE(has(broken.err, "grains_000001.vtp")) << broken.err;
  EXPECT_TRUE(has(broken.err, "is missing")) << broken.err;
}

// Class 7: a bed run resumed without --cache-dir finds its settled bed in the
// run's own cache folder, and settles nothing in the default cache.
TEST(CliResultFolder, ABedResumesWithItsOwnCache) {
  ScratchDir dir;
  const fs::path out = dir / "bed", cache = dir / "mycache", cwd = dir / "elsewhere";
  fs::create_directories(cwd);
  const InFolder in_cwd(cwd);  // the default cache once was ./results/cache here
  const auto first = cli_test::run({"run", "--scenario", "bed", "--grains", "20", "--frequency", "20", "--duration",
                                    "0.05", "--checkpoint-interval", "0.05", "--no-figures", "--cache-dir",
                                    cache.string(), "--out", out.string()},
                                   cwd);
  ASSERT_EQ(first.code, 0) << first.err;
  const auto resumed = cli_test::run({"run", "--resume", out.string(), "--duration", "0.1", "--no-figures"}, cwd);
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_FALSE(fs::exists(cwd / "results")) << resumed.err;
  EXPECT_FALSE(has(resumed.err, "settled and saved")) << resumed.err;
}

// Class 6: reproduce refuses a link at DIR/run before it computes anything.
TEST(CliResultFolder, ReproduceRefusesALinkedRunFolder) {
  ScratchDir dir;
  const fs::path out = dir / "paper";
  fs::create_directories(out);
  fs::create_directories(dir / "elsewhere");
  fs::create_directory_symlink(dir / "elsewhere", out / "run");
  const auto r = cli_test::run({"reproduce", "--out", out.string(), "--no-figures"}, dir.path());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(has(r.err, "run is a symbolic link")) << r.err;
  EXPECT_TRUE(fs::is_empty(dir / "elsewhere"));
  EXPECT_FALSE(fs::exists(out / "onset.csv"));
}

// What a killed command left (its temporary files, listed) goes with the next
// command; a .tmp file of the user's name pattern that the list does not name stays.
TEST(CliResultFolder, AKilledCommandsLeftoversGoWithTheNext) {
  ScratchDir dir;
  const fs::path out = dir / "run";
  ASSERT_EQ(cli_test::run(column_run(out), dir.path()).code, 0);
  // As a SIGKILL between mkstemps and rename leaves them: a temporary file, listed.
  cli_test::write_file(out / ".series.csv.Ab12Cd.tmp", "half a table");
  cli_test::write_file(out / ".shakedem-files",
                       read_file(out / ".shakedem-files") + "temp .series.csv.Ab12Cd.tmp\n");
  cli_test::write_file(out / ".notes.XyZ789.tmp", "the user's");
  ASSERT_EQ(cli_test::run(column_run(out), dir.path()).code, 0);
  EXPECT_FALSE(fs::exists(out / ".series.csv.Ab12Cd.tmp"));
  EXPECT_EQ(read_file(out / ".notes.XyZ789.tmp"), "the user's");
  // A list naming a path outside the folder is not followed.
  cli_test::write_file(dir / "victim.txt", "keep\n");
  cli_test::write_file(out / ".shakedem-files", read_file(out / ".shakedem-files") + "earlier ../victim.txt\n" +
                                                    "temp ../victim.txt\nearlier " + (dir / "victim.txt").string() +
                                                    "\n");
  ASSERT_EQ(cli_test::run(column_run(out), dir.path()).code, 0);
  EXPECT_EQ(read_file(dir / "victim.txt"), "keep\n");
}

}  // namespace
