// What the fuzz targets share: one scratch folder per process (mkdtemp),
// emptied after every input, and the environment that keeps the program from
// starting anything (SHAKEDEM_GNUPLOT names a program that does not exist).
//
// A target reports a finding by aborting with a message on stderr: libFuzzer
// (and the replay of tests/fuzz/replay_main.cpp) then keeps the input.
#pragma once

#include <fcntl.h>
#include <stdlib.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>

namespace shakedem_fuzz {

namespace fs = std::filesystem;

[[noreturn]] inline void finding(std::string_view what) {
  std::fprintf(stderr, "\nFUZZ FINDING: %.*s\n", static_cast<int>(what.size()), what.data());
  std::fflush(stderr);
  std::abort();
}

// Absolute: gnuplot is never found (posix_spawnp fails, the program says so, exit 4).
inline constexpr const char* kMissingGnuplot = "/nonexistent/shakedem-fuzz/gnuplot";

// The process's scratch folder, made on first use and removed at exit.
inline const fs::path& scratch() {
  static const fs::path dir = [] {
    ::setenv("SHAKEDEM_GNUPLOT", kMissingGnuplot, 1);
    ::unsetenv("SHAKEDEM_GNUPLOT_TIMEOUT");
    ::setenv("OMP_NUM_THREADS", "1", 0);
    std::string tmpl = (fs::temp_directory_path() / "shakedem_fuzz_XXXXXX").string();
    if (!::mkdtemp(tmpl.data())) finding("mkdtemp failed");
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(scratch(), ec);
    });
    return fs::path(tmpl);
  }();
  return dir;
}

// Removes everything an input left in the scratch folder (the folder stays).
inline void empty_scratch() {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(scratch(), ec)) {
    std::error_code rm;
    fs::remove_all(e.path(), rm);
  }
}

inline void write_bytes(const fs::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) finding("cannot write " + path.string());
}

// The working folder is the scratch folder while it lives, then the caller's
// again (libFuzzer's corpus and artifact paths may be relative to it).
class InScratch {
 public:
  InScratch() : back_(::open(".", O_RDONLY | O_DIRECTORY | O_CLOEXEC)) {
    if (back_ < 0 || ::chdir(scratch().c_str()) != 0) finding("cannot enter the scratch folder");
  }
  ~InScratch() {
    if (::fchdir(back_) != 0) finding("cannot leave the scratch folder");
    ::close(back_);
    empty_scratch();
  }
  InScratch(const InScratch&) = delete;
  InScratch& operator=(const InScratch&) = delete;

 private:
  int back_;
};

}  // namespace shakedem_fuzz
