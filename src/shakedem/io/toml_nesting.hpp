// How deep a TOML text nests, found by one cheap pass before it is parsed.
//
// toml++ parses and destroys a document by recursion: a table header or a
// dotted key nested some 50,000 levels deep ([a.a.a...], 100 kB) overflows
// the stack (issue 33). The pass below counts, without recursion, the depth
// every value would have in the document's tree: the segments of the last
// table header, the segments of a dotted key, and each inline table or array
// the value opens. It needs no valid TOML: on a broken text it may count
// wrong, and the parser then says what is broken.
#pragma once

#include <cstddef>
#include <string_view>
#include <vector>

namespace shakedem {

// The most levels a scenario nests: a scenario has a section, a key and at
// most an array (3); 64 leaves room for any hand-written file and stays far
// below what toml++'s recursion survives on an 8 MB stack.
inline constexpr int kMaxTomlNesting = 64;

struct TomlNesting {
  int depth = 0;  // the deepest value's level (a top-level key: 1)
  int line = 0;   // the line (1-based) where that depth is first reached
};

inline TomlNesting toml_nesting(std::string_view t) {
  TomlNesting out;
  int line = 1;
  std::size_t i = 0;
  const std::size_t n = t.size();
  auto note = [&](int depth) {
    if (depth > out.depth) out = {depth, line};
  };
  // Skips the string that starts at t[i] (basic, literal, or their multi-line forms).
  auto skip_string = [&] {
    const char q = t[i];
    const bool triple = i + 2 < n && t[i + 1] == q && t[i + 2] == q;
    i += triple ? 3 : 1;
    while (i < n) {
      const char c = t[i];
      if (c == '\n') {
        if (!triple) return;  // an unterminated one-line string: the parser says so
        ++line;
      }
      if (c == '\\' && q == '"' && i + 1 < n) {
        if (t[i + 1] == '\n') ++line;
        i += 2;
        continue;
      }
      if (c == q && !triple) {
        ++i;
        return;
      }
      if (c == q && i + 2 < n && t[i + 1] == q && t[i + 2] == q) {
        while (i < n && t[i] == q) ++i;  // """a"""" ends with the content's quotes
        return;
      }
      ++i;
    }
  };
  auto skip_comment = [&] {
    while (i < n && t[i] != '\n') ++i;
  };
  // A key (bare or quoted segments joined by dots) from t[i] up to `stop`:
  // its number of segments.
  auto key_segments = [&](char stop) {
    int segments = 1;
    while (i < n && t[i] != stop && t[i] != '\n') {
      if (t[i] == '"' || t[i] == '\'') {
        skip_string();
        continue;
      }
      if (t[i] == '.') ++segments;
      ++i;
    }
    return segments;
  };

  // The open inline tables and arrays: their kinds and the level of the
  // value each is (its keys or elements are one level deeper).
  struct Open {
    char kind;
    int level;
  };
  std::vector<Open> stack;
  int header = 0;   // the segments of the last table header
  int base = 0;     // the level of the value being read
  bool key = true;  // at a place where a key starts
  while (i < n) {
    const char c = t[i];
    if (c == '\n') {
      ++line, ++i;
      if (stack.empty()) key = true;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r') {
      ++i;
      continue;
    }
    if (c == '#') {
      skip_comment();
      continue;
    }
    if (key && stack.empty() && c == '[') {  // a table header [a.b] or [[a.b]]
      const bool array = i + 1 < n && t[i + 1] == '[';
      i += array ? 2 : 1;
      header = key_segments(']') + (array ? 1 : 0);
      note(header);
      while (i < n && t[i] != '\n' && t[i] != '#') ++i;
      continue;
    }
    if (c == ']' || c == '}') {
      if (!stack.empty()) stack.pop_back();
      base = stack.empty() ? header : stack.back().level + 1;
      key = false;  // the end of a value
      ++i;
      continue;
    }
    if (c == ',') {
      if (!stack.empty()) {
        base = stack.back().level + 1;
        key = stack.back().kind == '{';
      }
      ++i;
      continue;
    }
    if (key) {  // a key, up to its '='
      const int level = (stack.empty() ? header : stack.back().level) + key_segments('=');
      note(level);
      base = level;
      key = false;
      if (i < n && t[i] == '=') ++i;
      continue;
    }
    // A value.
    if (c == '"' || c == '\'') {
      skip_string();
      continue;
    }
    if (c == '[' || c == '{') {
      stack.push_back({c, base});
      if (c == '[') note(++base);
      key = c == '{';
      ++i;
      continue;
    }
    ++i;
  }
  return out;
}

}  // namespace shakedem
