// Files are written whole or not at all: the text goes to a temporary file in
// the same folder (a unique name: .NAME.XXXXXX.tmp), synced to disk, then
// renamed over the target (rename is atomic on POSIX file systems). A reader
// never sees half a file, an interrupted write leaves the previous version in
// place, and two writers never share a temporary file.
#pragma once

#include <stdlib.h>  // mkstemps
#include <sys/stat.h>  // fchmod, umask
#include <unistd.h>  // fsync, close

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>

#include <fmt/format.h>

#include "shakedem/base/error.hpp"
#include "shakedem/base/folder_lock.hpp"

namespace shakedem {

// A temporary file beside `target`, to be renamed over it: a new file with a
// unique name (mkstemp: created exclusively, so no existing file or symbolic
// link of that name is followed, and two writers of the same target never
// share one), removed again unless commit() renamed it.
// Every failure is an OutputError naming the file and the system's reason.

// After a failed write or sync of `path` (errno tells why).
[[noreturn]] inline void write_failed(const std::filesystem::path& path) {
  throw OutputError(fmt::format("writing {} failed: {}", path.string(), std::strerror(errno)));
}

class TempFile {
 public:
  explicit TempFile(const std::filesystem::path& target) : target_(target) {
    std::string leaf = target.filename().string();
    leaf.insert(0, 1, '.');
    leaf.append(".XXXXXX.tmp");
    std::string name = (target.parent_path() / leaf).string();
    const int fd = ::mkstemps(name.data(), 4);
    if (fd < 0)
      throw OutputError(
          fmt::format("cannot write a temporary file beside {}: {}", target.string(), std::strerror(errno)));
    path_ = name;
    // The mode of any file the user creates, 0666 less the umask (mkstemps gives 0600).
    static const mode_t mode = [] { const mode_t m = ::umask(0); ::umask(m); return 0666 & ~m; }();
    (void)::fchmod(fd, mode);  // if it fails, the file stays private
    file_ = ::fdopen(fd, "w");
    if (!file_) {
      ::close(fd);
      std::error_code ec;
      std::filesystem::remove(path_, ec);
      throw OutputError(fmt::format("cannot write {}", path_.string()));
    }
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() {
    if (file_) std::fclose(file_);
    if (!committed_ && !published_) {
      std::error_code ec;
      std::filesystem::remove(path_, ec);
    }
  }
  std::FILE* get() const { return file_; }
  const std::filesystem::path& path() const { return path_; }
  // Flushes, syncs to disk and renames the file over the target.
  void commit() {
    const bool ok = std::fflush(file_) == 0 && ::fsync(::fileno(file_)) == 0;
    const bool closed = std::fclose(file_) == 0;
    file_ = nullptr;
    if (!ok || !closed) write_failed(target_);
    if (!published_) rename_to_target();
    committed_ = true;
  }
  // Flushes and syncs what is written so far and renames the file over the
  // target now, and stays open: what follows is appended to the target
  // itself (a growing table whose rows up to here are safe on disk, for a run
  // that checkpoints; commit() then only closes it). Never removed after this.
  void publish() {
    if (!(std::fflush(file_) == 0 && ::fsync(::fileno(file_)) == 0)) write_failed(target_);
    if (!published_) rename_to_target();
    published_ = true;
  }

 private:
  void rename_to_target() {
    std::error_code ec;
    std::filesystem::rename(path_, target_, ec);
    if (ec)
      throw OutputError(fmt::format("cannot rename {} to {}: {}", path_.string(), target_.string(), ec.message()));
  }
  std::filesystem::path target_, path_;
  std::FILE* file_ = nullptr;
  bool committed_ = false;
  bool published_ = false;
};

// A TempFile for an output `target` the user named with `option` (--out):
// a ParameterError naming the option and the folder if it cannot be created.
inline TempFile output_temp_file(const std::filesystem::path& target, std::string_view option) {
  try {
    return TempFile(target);
  } catch (const std::runtime_error&) {
    throw ParameterError(
        fmt::format("{} = {}: cannot write {}", option, target.parent_path().string(), target.filename().string()));
  }
}

inline void write_file_atomically(const std::filesystem::path& path, std::string_view text) {
  TempFile tmp(path);
  if (std::fwrite(text.data(), 1, text.size(), tmp.get()) != text.size())
    write_failed(path);
  tmp.commit();
}

// The first `max_bytes` bytes of a file (fewer if it is shorter; empty if it
// cannot be read).
inline std::string read_prefix(const std::filesystem::path& path, std::int64_t max_bytes) {
  std::string out;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return out;
  char buf[1 << 16];
  while (static_cast<std::int64_t>(out.size()) < max_bytes) {
    const std::size_t want =
        static_cast<std::size_t>(std::min<std::int64_t>(sizeof buf, max_bytes - static_cast<std::int64_t>(out.size())));
    const std::size_t got = std::fread(buf, 1, want, f);
    out.append(buf, got);
    if (got < want) break;
  }
  std::fclose(f);
  return out;
}

// A whole input file the user named with `what` (an option or key): a
// ParameterError if it is missing, a folder, unreadable, or longer than
// max_bytes (a device such as /dev/zero is refused instead of read for ever).
inline std::string read_input_file(const std::filesystem::path& path, std::string_view what,
                                   std::int64_t max_bytes) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec) || !std::filesystem::exists(path, ec))
    throw ParameterError(fmt::format("{} = {}: cannot read the file (missing or not a file)", what, path.string()));
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw ParameterError(fmt::format("{} = {}: cannot read the file (missing or not a file)", what, path.string()));
  std::fclose(f);
  std::string text = read_prefix(path, max_bytes + 1);
  if (static_cast<std::int64_t>(text.size()) > max_bytes)
    throw ParameterError(fmt::format("{} = {}: longer than {} bytes, the most such a file may have", what,
                                     path.string(), max_bytes));
  return text;
}

// Creates DIR (and parents); a ParameterError naming the option if impossible.
inline void make_output_dir(const std::filesystem::path& dir, std::string_view option) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw ParameterError(fmt::format("{} = {}: cannot create the folder ({})", option, dir.string(),
                                     ec ? ec.message() : "a file of that name exists"));
}

// DIR/NAME, a folder inside a result folder; a symbolic link there is
// refused (it would send the writes elsewhere).
inline void make_subfolder(const std::filesystem::path& dir, std::string_view name, std::string_view option) {
  const std::filesystem::path sub = dir / name;
  if (std::filesystem::is_symlink(sub))
    throw ParameterError(fmt::format("{} = {}: {} is a symbolic link; shakedem writes only into real folders there",
                                     option, dir.string(), sub.filename().string()));
  make_output_dir(sub, option);
}

// A result folder: make_output_dir, then this process's lock on it
// (base/folder_lock.hpp): a second writer is refused naming the holder.
inline void make_result_dir(const std::filesystem::path& dir, std::string_view option) {
  make_output_dir(dir, option);
  lock_folder(dir, option);
}

}  // namespace shakedem
