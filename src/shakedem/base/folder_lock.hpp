// One writer per result folder. A command that writes into DIR holds an
// exclusive lock (flock) on DIR/.shakedem.lock for the rest of its life; a
// second shakedem that wants to write there is refused at once (exit 2) with a
// message naming the holder (its pid, command line and start time, which the
// holder writes into the file). The kernel drops the lock when the holder
// exits, however it exits, so a killed run leaves no stale lock. A command that
// ends (done, refused, stopped, interrupted) removes the file while it still
// holds the lock; a writer that took a lock on a file since removed or replaced
// (the same inode no longer at the path) lets it go and takes the new one, so
// at most one live process ever holds DIR's lock, and none removes another's.
#pragma once

#include <fcntl.h>
#include <fmt/chrono.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <string>
#include <string_view>

#include "shakedem/base/error.hpp"

namespace shakedem {

inline constexpr const char* kFolderLockName = ".shakedem.lock";

namespace folder_lock_detail {
// This process's command line, words separated by spaces (Linux /proc).
inline std::string own_command_line() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!raw.empty() && raw.back() == '\0') raw.pop_back();
  for (char& c : raw)
    if (c == '\0') c = ' ';
  return raw.size() > 300 ? raw.substr(0, 300) + " ..." : raw;
}
struct Held {
  std::mutex mutex;
  struct Lock {
    int fd;
    std::filesystem::path file;
  };
  std::map<std::string, Lock> fds;  // canonical folder -> its open lock file
};
inline Held& held() {
  static Held h;
  return h;
}
// The open lock file `fd` is the one at `file` (not removed or replaced since it was opened).
inline bool still_at(int fd, const std::filesystem::path& file) {
  struct stat open_one {}, at_path {};
  return ::fstat(fd, &open_one) == 0 && ::lstat(file.c_str(), &at_path) == 0 && open_one.st_dev == at_path.st_dev &&
         open_one.st_ino == at_path.st_ino;
}
}  // namespace folder_lock_detail

// Takes DIR's lock for this process (again: nothing to do), or throws a
// ParameterError naming `option`, the folder and the holder. DIR must exist.
inline void lock_folder(const std::filesystem::path& dir, std::string_view option) {
  using namespace folder_lock_detail;
  std::error_code ec;
  const std::string key = std::filesystem::weakly_canonical(dir, ec).string();
  Held& h = held();
  const std::lock_guard<std::mutex> guard(h.mutex);
  if (h.fds.count(key)) return;
  const std::filesystem::path file = dir / kFolderLockName;
  int fd = -1;
  // A holder that ends removes the file after we opened it: ours is then no
  // longer the folder's lock; open the path again (a few times at most).
  for (int attempt = 0; fd < 0; ++attempt) {
    // O_NOFOLLOW: a symbolic link planted as the lock file is not followed.
    fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0)
      throw ParameterError(fmt::format("{} = {}: cannot open its lock file {} ({})", option, dir.string(),
                                       kFolderLockName, std::strerror(errno)));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      std::string holder(512, '\0');
      const ssize_t got = ::pread(fd, holder.data(), holder.size(), 0);
      holder.resize(got > 0 ? static_cast<std::size_t>(got) : 0);
      while (!holder.empty() && (holder.back() == '\n' || holder.back() == '\0')) holder.pop_back();
      ::close(fd);
      for (char& c : holder)
        if (static_cast<unsigned char>(c) < 0x20) c = ' ';
      throw ParameterError(
          fmt::format("{} = {}: another shakedem is writing there ({}); wait for it to finish or "
                      "choose another folder",
                      option, dir.string(), holder.empty() ? "holder unknown" : holder));
    }
    if (!still_at(fd, file)) {
      ::close(fd);
      fd = -1;
      if (attempt == 100)
        throw ParameterError(fmt::format("{} = {}: its lock file {} keeps being replaced; is another program "
                                         "removing it?",
                                         option, dir.string(), kFolderLockName));
    }
  }
  const std::string me = fmt::format("pid {}, `{}`, since {:%Y-%m-%d %H:%M:%S} UTC\n", ::getpid(), own_command_line(),
                                     std::chrono::floor<std::chrono::seconds>(std::chrono::system_clock::now()));
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, me.data(), me.size(), 0) != static_cast<ssize_t>(me.size())) {
    // The lock holds without the note; a refused writer then says "holder unknown".
  }
  h.fds[key] = {fd, file};  // held until the command ends (unlock_all_folders) or the process exits
}

// Drops every lock this process holds, once its command is done however it
// ended (the program, and the Python module between commands): removes each
// lock file while still holding it, if it is still the one at its path, then
// closes it. A folder removed meanwhile is nothing to do.
inline void unlock_all_folders() {
  auto& h = folder_lock_detail::held();
  std::lock_guard lock(h.mutex);
  for (const auto& [dir, held_lock] : h.fds) {
    if (folder_lock_detail::still_at(held_lock.fd, held_lock.file)) ::unlink(held_lock.file.c_str());
    ::close(held_lock.fd);
  }
  h.fds.clear();
}

}  // namespace shakedem
