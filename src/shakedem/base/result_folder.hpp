// A result folder knows what it holds. DIR/.shakedem-files lists the kind of
// result that shakedem wrote there (a column run, a sweep, ...) and every file
// a shakedem command wrote in it; a command removes only files listed there
// and never overwrites a file that is not (it refuses instead, naming it).
//
//   open_result_folder(DIR, "--out", kind, how)   creates DIR, takes its lock
//       (base/folder_lock.hpp) and reads the list. Refused, with one line that
//       says what to do: a folder that holds another kind of result (unless
//       --force, which removes that result's listed files and says so), one
//       whose names this kind writes are not listed (the user's own files:
//       never touched, --force or not), a run's unfinished checkpoint (resume
//       it, or --force).
//   TempFile (base/atomic_file.hpp) lists each file before renaming it into
//       place inside an open folder, and each of its temporary files, so
//       that the next command can remove what an interrupted one left.
//   remove_earlier_outputs(DIR)   a run that replaces an earlier run of its
//       kind removes the earlier run's listed files it has not written again.
//   finish_result_folder(DIR)     the run is complete (no unfinished checkpoint).
//
// The list is a text file, one entry a line: `kind NAME`, `state running` or
// `state finished`, `file PATH` (written by this run), `earlier PATH` (by an
// earlier run that this one replaces), `temp PATH` (a temporary file, renamed
// or removed when its writer ends). Appended while a command runs (a line is
// one write(2) on an O_APPEND descriptor), rewritten whole when it opens.
#pragma once

#include <fcntl.h>
#include <stdlib.h>  // mkstemps
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <fmt/format.h>

#include "shakedem/base/error.hpp"
#include "shakedem/base/folder_lock.hpp"

namespace shakedem {

inline constexpr const char* kManifestName = ".shakedem-files";

// What one kind of command writes at the top of its folder: "NAME" a file,
// "NAME/" a folder and what is in it, "PREFIX*" any name that starts so.
// A name that exists there but is not in the list refuses the folder before
// anything runs (it is the user's); the write-time check in TempFile covers
// whatever this list would miss.
struct FolderKind {
  std::string_view name;  // as messages say it: "column run", "sweep", ...
  std::vector<std::string_view> outputs;
  // True: a new run replaces what an earlier run of this kind left (run,
  // collide); false: the folder accumulates points (sweep, states, reproduce).
  bool replaces = false;
};

enum class FolderOpen {
  fresh,   // a new command's results (a run starts again; a sweep adds points)
  resume,  // `run --resume`: the same run continues, its files stay its own
  adopt,   // `plot`: redraws a folder of any kind; the kind stays
};

// Creates DIR (and parents); a ParameterError naming the option if impossible.
inline void make_output_dir(const std::filesystem::path& dir, std::string_view option) {
  if (dir.empty())
    throw ParameterError(fmt::format("{} = \"\": an empty folder name; give a folder (\".\" for this one)", option));
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw ParameterError(fmt::format("{} = {}: cannot create the folder ({})", option, escaped(dir.string()),
                                     ec ? ec.message() : "a file of that name exists"));
}

// DIR/NAME, a folder inside a result folder; a symbolic link there is
// refused (it would send the writes elsewhere).
inline void make_subfolder(const std::filesystem::path& dir, std::string_view name, std::string_view option) {
  const std::filesystem::path sub = dir / name;
  if (std::filesystem::is_symlink(sub))
    throw ParameterError(fmt::format("{} = {}: {} is a symbolic link; shakedem writes only into real folders there",
                                     option, escaped(dir.string()), escaped(sub.filename().string())));
  make_output_dir(sub, option);
}

// The mode of any file the user creates, 0666 less the umask (mkstemps gives
// 0600), read once.
inline mode_t file_mode_of_umask() {
  static const mode_t mode = [] {
    const mode_t m = ::umask(0);
    ::umask(m);
    return static_cast<mode_t>(0666 & ~m);
  }();
  return mode;
}

namespace result_folder_detail {

struct Open {
  std::filesystem::path dir;  // as the command named it, for messages
  std::string kind;
  std::set<std::string> files, earlier, temps;
  int fd = -1;  // the list, opened for appending
  bool exempt = false;  // a cache: no list, whatever folder holds it
};

struct Registry {
  std::mutex mutex;
  std::map<std::string, Open> open;  // canonical folder -> its list
};
inline Registry& registry() {
  static Registry r;
  return r;
}

inline std::string canonical_key(const std::filesystem::path& p) {
  std::error_code ec;
  std::filesystem::path c = std::filesystem::weakly_canonical(p, ec);
  if (ec) c = std::filesystem::absolute(p, ec);
  return c.lexically_normal().string();
}

// The open folder that holds `path` (the nearest one above it) and the path
// relative to it; nullptr if none. Under the registry's mutex.
inline Open* holder_of(const std::filesystem::path& path, std::string& rel) {
  Registry& r = registry();
  if (r.open.empty()) return nullptr;
  const std::filesystem::path full(canonical_key(path.parent_path().empty() ? "." : path.parent_path()));
  std::filesystem::path p = full;
  while (true) {
    if (auto it = r.open.find(p.string()); it != r.open.end()) {
      if (it->second.exempt) return nullptr;
      rel = (std::filesystem::path(full).lexically_relative(p) / path.filename()).lexically_normal().generic_string();
      return &it->second;
    }
    if (!p.has_relative_path()) return nullptr;
    p = p.parent_path();
  }
}

inline void append(Open& f, std::string_view tag, std::string_view rel) {
  if (rel.find('\n') != std::string_view::npos || rel.empty()) return;  // never listed: never removed
  const std::string line = fmt::format("{} {}\n", tag, rel);
  if (f.fd < 0 || ::write(f.fd, line.data(), line.size()) != static_cast<ssize_t>(line.size()))
    throw OutputError(fmt::format("writing {} failed: {}", (f.dir / kManifestName).string(), std::strerror(errno)));
}

inline std::string text_of(const Open& f, std::string_view state) {
  std::string t = "# shakedem: the files shakedem wrote in this folder (it removes only these; do not edit)\n";
  t += fmt::format("kind {}\nstate {}\n", f.kind, state);
  for (const std::string& e : f.earlier) t += "earlier " + e + "\n";
  for (const std::string& e : f.files) t += "file " + e + "\n";
  for (const std::string& e : f.temps) t += "temp " + e + "\n";
  return t;
}

// Writes the list whole (a temporary file, synced, renamed) and reopens it for appending.
inline void rewrite(Open& f, std::string_view state) {
  const std::filesystem::path target = f.dir / kManifestName;
  std::string name = (f.dir / ".shakedem-files.XXXXXX.tmp").string();
  const int fd = ::mkstemps(name.data(), 4);
  if (fd < 0) throw OutputError(fmt::format("cannot write {}: {}", target.string(), std::strerror(errno)));
  const std::string text = text_of(f, state);
  (void)::fchmod(fd, file_mode_of_umask());  // if it fails, the list stays private
  const bool ok = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size()) && ::fsync(fd) == 0;
  ::close(fd);
  if (!ok || std::rename(name.c_str(), target.c_str()) != 0) {
    const int err = errno;
    ::unlink(name.c_str());
    throw OutputError(fmt::format("writing {} failed: {}", target.string(), std::strerror(err)));
  }
  if (f.fd >= 0) ::close(f.fd);
  f.fd = ::open(target.c_str(), O_WRONLY | O_APPEND | O_NOFOLLOW | O_CLOEXEC);
  if (f.fd < 0) throw OutputError(fmt::format("cannot open {}: {}", target.string(), std::strerror(errno)));
}

struct Listed {
  bool present = false;
  std::string kind, state;
  std::set<std::string> files, earlier, temps;
};

// An entry must stay inside the folder: no absolute path, no "..".
inline bool inside(const std::string& rel) {
  const std::filesystem::path p(rel);
  if (p.is_absolute() || rel.empty()) return false;
  for (const auto& part : p)
    if (part == "..") return false;
  return true;
}

inline Listed read_list(const std::filesystem::path& dir) {
  Listed l;
  const std::filesystem::path file = dir / kManifestName;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(std::filesystem::symlink_status(file, ec))) return l;
  std::ifstream in(file);
  l.present = static_cast<bool>(in);
  std::string line;
  while (std::getline(in, line)) {
    const std::size_t sp = line.find(' ');
    if (line.empty() || line[0] == '#' || sp == std::string::npos) continue;
    const std::string tag = line.substr(0, sp), rest = line.substr(sp + 1);
    if (tag == "kind") l.kind = rest;
    else if (tag == "state") l.state = rest;
    else if (!inside(rest)) continue;
    else if (tag == "file") l.files.insert(rest), l.earlier.erase(rest);
    else if (tag == "earlier") l.earlier.insert(rest);
    else if (tag == "temp") l.temps.insert(rest);
  }
  return l;
}

inline bool exists_entry(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::symlink_status(p, ec).type() != std::filesystem::file_type::not_found && !ec;
}

// Removes DIR/REL (a file or a link, never what a link points to), then its
// folders up to DIR while they are empty. Nothing behind a link: a folder on
// the way that is a link (planted since) leaves the entry where it is.
inline void remove_listed(const std::filesystem::path& dir, const std::string& rel) {
  std::error_code ec;
  std::filesystem::path on_the_way = dir;
  for (const auto& part : std::filesystem::path(rel).parent_path()) {
    on_the_way /= part;
    if (!std::filesystem::is_directory(std::filesystem::symlink_status(on_the_way, ec))) return;
  }
  const std::filesystem::path p = dir / rel;
  if (std::filesystem::is_directory(std::filesystem::symlink_status(p, ec))) return;
  std::filesystem::remove(p, ec);
  for (std::filesystem::path up = std::filesystem::path(rel).parent_path(); !up.empty(); up = up.parent_path())
    if (!std::filesystem::remove(dir / up, ec)) break;  // not empty (or not there): stop
}

inline bool matches(std::string_view pattern, const std::string& name, bool& folder) {
  folder = false;
  if (pattern.ends_with('/')) {
    folder = true;
    return name == pattern.substr(0, pattern.size() - 1);
  }
  if (pattern.ends_with('*')) return name.starts_with(pattern.substr(0, pattern.size() - 1));
  return name == pattern;
}

// True if the list holds NAME, or something inside the folder NAME.
inline bool lists(const Listed& l, const std::string& name) {
  for (const std::set<std::string>* s : {&l.files, &l.earlier})
    for (const std::string& e : *s)
      if (e == name || e.starts_with(name + "/")) return true;
  return false;
}

inline std::string names_of(const std::vector<std::string>& v) {
  std::string out;
  for (std::size_t k = 0; k < v.size() && k < 4; ++k) out += (k ? ", " : "") + escaped(v[k]);
  if (v.size() > 4) out += fmt::format(" and {} more", v.size() - 4);
  return out;
}

// Lists REL (about to be renamed to `target`) in f; a target that exists
// unlisted is the user's: an OutputError, nothing is overwritten.
inline void claim(Open& f, const std::string& rel, const std::filesystem::path& target) {
  if (f.files.count(rel)) return;
  if (!f.earlier.count(rel) && exists_entry(target))
    throw OutputError(fmt::format("{}: not written by shakedem ({} does not list it); shakedem never overwrites it: "
                                  "move it away, or choose another folder",
                                  escaped(target.string()), (f.dir / kManifestName).string()));
  f.earlier.erase(rel);
  f.files.insert(rel);
  append(f, "file", rel);
}

}  // namespace result_folder_detail

// Opens DIR as a result folder of `kind` for this process (see the top of
// this file). `force`: the user's --force: a folder of another kind loses that
// kind's listed files, an unfinished checkpoint is dropped; said on stderr.
inline void open_result_folder(const std::filesystem::path& dir, std::string_view option, const FolderKind& kind,
                               FolderOpen how = FolderOpen::fresh, bool force = false) {
  using namespace result_folder_detail;
  make_output_dir(dir, option);
  lock_folder(dir, option);
  Registry& reg = registry();
  const std::lock_guard guard(reg.mutex);
  const std::string key = canonical_key(dir);
  if (reg.open.count(key)) return;  // opened before by this process (reproduce's sweep and figures)
  Listed l = read_list(dir);
  const std::string where = escaped(dir.string());
  if (how == FolderOpen::resume && (!l.present || l.kind != kind.name))
    throw ParameterError(fmt::format("{} = {}: holds no {} that shakedem wrote ({} missing or of another kind); "
                                     "start a new run with --out",
                                     option, where, kind.name, kManifestName));
  if (how != FolderOpen::adopt && l.present && l.kind != kind.name) {
    std::vector<std::string> theirs(l.files.begin(), l.files.end());
    theirs.insert(theirs.end(), l.earlier.begin(), l.earlier.end());
    if (!force)
      throw ParameterError(fmt::format(
          "{} = {}: holds the results of a {} ({}); choose another folder for this {}, or add --force to remove "
          "the {} files shakedem wrote there",
          option, where, escaped(l.kind), kManifestName, kind.name, theirs.size()));
    fmt::print(stderr, "shakedem: --force: removing the {} files of the {} in {}: {}\n", theirs.size(),
               escaped(l.kind), where, names_of(theirs));
    for (const std::string& e : theirs) remove_listed(dir, e);
    l = Listed{};
  }
  // Names this kind writes that are there but not listed: the user's.
  if (how != FolderOpen::adopt) {
    std::vector<std::string> foreign;
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
      const std::string name = entry.path().filename().string();
      for (std::string_view pattern : kind.outputs) {
        bool folder = false;
        if (!matches(pattern, name, folder) || lists(l, name)) continue;
        if (folder && std::filesystem::is_regular_file(entry.path() / kManifestName)) continue;  // a nested folder's
        if (folder && std::filesystem::is_directory(entry.symlink_status()) && std::filesystem::is_empty(entry.path(), ec))
          continue;  // an empty folder holds nothing to lose
        foreign.push_back(name);
        break;
      }
    }
    std::sort(foreign.begin(), foreign.end());
    if (!foreign.empty())
      throw ParameterError(fmt::format(
          "{} = {}: {} {} not written there by shakedem ({} does not list {}); shakedem never overwrites or removes "
          "what it did not write: choose another folder, or move {} away",
          option, where, names_of(foreign), foreign.size() == 1 ? "was" : "were", kManifestName,
          foreign.size() == 1 ? "it" : "them", foreign.size() == 1 ? "it" : "them"));
  }
  if (how == FolderOpen::fresh && kind.replaces && l.kind == kind.name && l.state != "finished" &&
      (l.files.count("checkpoint") || l.earlier.count("checkpoint")) && exists_entry(dir / "checkpoint")) {
    if (!force)
      throw ParameterError(fmt::format("{} = {}: holds an unfinished {} ({}/checkpoint); continue it with `shakedem "
                                       "run --resume {}`, choose another folder, or add --force to start again from "
                                       "t = 0 (removes that checkpoint)",
                                       option, where, kind.name, where, where));
    fmt::print(stderr, "shakedem: --force: removing the unfinished run's checkpoint {}/checkpoint\n", where);
  }
  Open f;
  f.dir = dir;
  f.kind = l.present && how == FolderOpen::adopt ? l.kind : std::string(kind.name);
  for (const std::string& t : l.temps) {  // left by a command that was killed: its own, by their random names
    std::error_code ec;
    if (std::filesystem::is_directory(std::filesystem::symlink_status(dir / t, ec)))
      std::filesystem::remove_all(dir / t, ec);
    else
      remove_listed(dir, t);
  }
  f.files = l.files;
  f.earlier = l.earlier;
  if (how == FolderOpen::fresh && kind.replaces) {
    f.earlier.insert(f.files.begin(), f.files.end());
    f.files.clear();
    if (f.earlier.erase("checkpoint")) remove_listed(dir, "checkpoint");  // the earlier run's: stale now
  }
  rewrite(f, how == FolderOpen::adopt && !l.state.empty() ? l.state : "running");
  reg.open.emplace(key, std::move(f));
}

// TempFile's hooks. A file about to be renamed to `target` inside an open
// folder is listed first; a target there that exists but is not listed is
// the user's: an OutputError, nothing is overwritten.
namespace result_folder_detail {
// `change(folder, rel)` on the open folder that holds `path`, if any.
template <class F>
void with_holder(const std::filesystem::path& path, F change) {
  Registry& reg = registry();
  const std::lock_guard guard(reg.mutex);
  std::string rel;
  if (Open* f = holder_of(path, rel)) change(*f, rel);
}
}  // namespace result_folder_detail

inline void claim_output(const std::filesystem::path& target) {
  using namespace result_folder_detail;
  with_holder(target, [&](Open& f, const std::string& rel) { claim(f, rel, target); });
}
inline void note_temporary(const std::filesystem::path& temp) {
  using namespace result_folder_detail;
  with_holder(temp, [](Open& f, const std::string& rel) {
    if (f.temps.insert(rel).second) append(f, "temp", rel);
  });
}

// A listed file this command removes (a checkpoint a finished run keeps not).
inline void remove_output(const std::filesystem::path& path) {
  using namespace result_folder_detail;
  with_holder(path, [](Open& f, const std::string& rel) {
    if (!(f.files.count(rel) || f.earlier.count(rel))) return;  // not ours: stays
    remove_listed(f.dir, rel);
    f.files.erase(rel);
    f.earlier.erase(rel);
  });
}

namespace result_folder_detail {
// `change` on DIR's list, if this process opened DIR.
template <class F>
void with_open_folder(const std::filesystem::path& dir, F change) {
  Registry& reg = registry();
  const std::lock_guard guard(reg.mutex);
  if (auto it = reg.open.find(canonical_key(dir)); it != reg.open.end()) change(it->second);
}
}  // namespace result_folder_detail

// The earlier run's listed files that this run has not written again.
inline void remove_earlier_outputs(const std::filesystem::path& dir) {
  using namespace result_folder_detail;
  with_open_folder(dir, [](Open& f) {
    for (const std::string& e : f.earlier) remove_listed(f.dir, e);
    f.earlier.clear();
    rewrite(f, "running");
  });
}

// The command's work in DIR is complete: its list says so (a checkpoint
// there is no longer an unfinished run's), without its temporary files.
inline void finish_result_folder(const std::filesystem::path& dir) {
  using namespace result_folder_detail;
  with_open_folder(dir, [](Open& f) {
    for (auto t = f.temps.begin(); t != f.temps.end();)
      t = exists_entry(f.dir / *t) ? std::next(t) : f.temps.erase(t);
    rewrite(f, "finished");
  });
}

// DIR holds a cache that commands share (the settled beds): its files are
// not listed, also where it lies inside a result folder.
inline void exempt_from_lists(const std::filesystem::path& dir) {
  using namespace result_folder_detail;
  Registry& reg = registry();
  const std::lock_guard guard(reg.mutex);
  Open f;
  f.dir = dir;
  f.exempt = true;
  reg.open.emplace(canonical_key(dir), std::move(f));
}

// Forgets every open folder (the Python module, between commands; with
// unlock_all_folders).
inline void close_result_folders() {
  using namespace result_folder_detail;
  Registry& reg = registry();
  const std::lock_guard guard(reg.mutex);
  for (auto& [key, f] : reg.open)
    if (f.fd >= 0) ::close(f.fd);
  reg.open.clear();
}

}  // namespace shakedem
