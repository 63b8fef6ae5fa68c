// Files are written whole or not at all: the text goes to a temporary file in
// the same folder, which is then renamed over the target (rename is atomic on
// POSIX file systems). A reader never sees half a file, and an interrupted
// write leaves the previous version in place.
#pragma once

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string_view>
#include <system_error>

#include <fmt/format.h>

#include "shakedem/base/error.hpp"

namespace shakedem {

inline void write_file_atomically(const std::filesystem::path& path, std::string_view text) {
  namespace fs = std::filesystem;
  const fs::path tmp = path.parent_path() / (path.filename().string() + ".tmp");
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(fmt::format("cannot write {}", tmp.string()));
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.flush();
    if (!out) throw std::runtime_error(fmt::format("writing {} failed (disk full?)", tmp.string()));
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw std::runtime_error(fmt::format("cannot rename {} to {}: {}", tmp.string(), path.string(), ec.message()));
}

// Creates DIR (and parents); a ParameterError naming the option if impossible.
inline void make_output_dir(const std::filesystem::path& dir, std::string_view option) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw ParameterError(fmt::format("{} = {}: cannot create the folder ({})", option, dir.string(),
                                     ec ? ec.message() : "a file of that name exists"));
}

}  // namespace shakedem
