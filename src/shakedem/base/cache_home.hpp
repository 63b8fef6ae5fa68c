// Where shakedem keeps what commands share between runs (the settled beds):
// the XDG base directory specification's cache, $XDG_CACHE_HOME/shakedem, or
// ~/.cache/shakedem where XDG_CACHE_HOME is unset or relative (the
// specification ignores a relative one). With neither variable (a bare batch
// job) the working folder's results/cache, and a note that says so.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

namespace shakedem {

struct CacheHome {
  std::filesystem::path dir;
  std::string fallback_note;  // non-empty: neither variable was set; says where instead
};

inline CacheHome default_cache_home() {
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  if (xdg && *xdg && std::filesystem::path(xdg).is_absolute()) return {std::filesystem::path(xdg) / "shakedem", ""};
  const char* home = std::getenv("HOME");
  if (home && *home) return {std::filesystem::path(home) / ".cache" / "shakedem", ""};
  return {"results/cache",
          "neither XDG_CACHE_HOME nor HOME is set: settled beds are cached in results/cache of the working folder "
          "(--cache-dir DIR: another folder)"};
}

}  // namespace shakedem
