// Files are written whole or not at all: the text goes to a temporary file in
// the same folder (a unique name: .NAME.XXXXXX.tmp), synced to disk, then
// renamed over the target (rename is atomic on POSIX file systems). A reader
// never sees half a file, an interrupted write leaves the previous version in
// place, and two writers never share a temporary file.
#pragma once

#include <fcntl.h>  // open
#include <stdlib.h>  // mkstemps
#include <sys/stat.h>  // fstat, fchmod, umask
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
#include "shakedem/base/result_folder.hpp"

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
    const mode_t mode = file_mode_of_umask();
    (void)::fchmod(fd, mode);  // if it fails, the file stays private
    try {
      note_temporary(path_);  // inside a result folder: listed, so that a killed run's is removed later
    } catch (...) {
      ::close(fd);
      ::unlink(name.c_str());
      throw;
    }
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
    claim_output(target_);  // inside a result folder: listed first; a file the user's is refused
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

// A new private folder DIR/PREFIX.XXXXXX (mkdtemp: created here, mode 0700),
// listed as a temporary of DIR's result folder; removed, with what is in it,
// when this object goes. For a tool that writes files of its own (gnuplot).
class PrivateFolder {
 public:
  PrivateFolder(const std::filesystem::path& dir, std::string_view prefix) {
    std::string name = (dir / (std::string(prefix) + ".XXXXXX")).string();
    if (!::mkdtemp(name.data()))
      throw OutputError(fmt::format("cannot make a temporary folder in {}: {}", dir.string(), std::strerror(errno)));
    path_ = name;
    note_temporary(path_);
  }
  PrivateFolder(const PrivateFolder&) = delete;
  PrivateFolder& operator=(const PrivateFolder&) = delete;
  ~PrivateFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::string name() const { return path_.filename().string(); }

 private:
  std::filesystem::path path_;
};

// A finished file renamed to `target` (in the same file system), listed
// first inside a result folder (a target the user's is refused).
inline void publish_file(const std::filesystem::path& from, const std::filesystem::path& target) {
  claim_output(target);
  std::error_code ec;
  std::filesystem::rename(from, target, ec);
  if (ec) throw OutputError(fmt::format("cannot rename {} to {}: {}", from.string(), target.string(), ec.message()));
}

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
// ParameterError if it is missing, unreadable, not a regular file (a folder,
// a FIFO that would block the open for ever, a device such as /dev/zero), or
// longer than max_bytes. Opened without blocking and checked on the open
// descriptor, so a FIFO put in the file's place cannot block either.
inline std::string read_input_file(const std::filesystem::path& path, std::string_view what,
                                   std::int64_t max_bytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0)
    throw ParameterError(fmt::format("{} = {}: cannot read the file (missing or not a file)", what, path.string()));
  struct stat st {};
  const bool regular = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode);
  std::string text;
  char buf[1 << 16];
  while (regular && static_cast<std::int64_t>(text.size()) <= max_bytes) {
    const ssize_t got = ::read(fd, buf, sizeof buf);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) break;
    text.append(buf, static_cast<std::size_t>(got));
  }
  ::close(fd);
  if (!regular)
    throw ParameterError(fmt::format("{} = {}: not a regular file (a folder, FIFO or device); give a file", what,
                                     path.string()));
  if (static_cast<std::int64_t>(text.size()) > max_bytes)
    throw ParameterError(fmt::format("{} = {}: longer than {} bytes, the most such a file may have", what,
                                     path.string(), max_bytes));
  return text;
}

}  // namespace shakedem
