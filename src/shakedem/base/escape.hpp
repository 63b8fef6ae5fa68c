// The one place where a user's text (a file path, a scenario's source, a keyword,
// a value typed) is made safe for where it goes: one function per output format.
// Each keeps a string on its line and inside its quotes, whatever bytes it holds
// (newlines, control characters, DEL, C1 controls, U+2028/U+2029, bidirectional
// overrides, broken UTF-8), so it can neither start a command of its own in a
// generated file nor break a one-line message.
//
//   message(s)         a terminal or log line; the visible escapes below
//   path(p)            message() of a path
//   lammps_comment(s)  text after `#` in a LAMMPS input deck
//   lammps_string(s)   a double-quoted LAMMPS argument
//   toml_string(s)     a TOML basic string, quotes included (reads back as s)
//   toml_comment(s)    text after `#` in a TOML file
//   csv_field(s)       one field of a CSV row (RFC 4180 quoting), on one line
//   html(s)            HTML text or an attribute value in double quotes
//   gnuplot_string(s)  a double-quoted gnuplot string (reads back as s)
//
// The visible escapes of message(): a byte of C0 (< 0x20), DEL (0x7f) or one
// that is not UTF-8 as \xNN; a C1 control (U+0080..U+009F), a line or paragraph
// separator (U+2028, U+2029), a bidirectional mark, embedding, override or
// isolate (U+061C, U+200E, U+200F, U+202A..U+202E, U+2066..U+2069) and U+FEFF as
// \uNNNN. Printable ASCII and other UTF-8 pass as they are; a backslash too, so
// message() of its own output is that output (a text escaped twice reads the same).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include <fmt/format.h>

namespace shakedem::escape {

namespace detail {

// The code point at text[k] and its length in bytes; length 0 for a byte that
// does not start well-formed UTF-8 (overlong forms, surrogates and > U+10FFFF too).
struct CodePoint {
  std::uint32_t value = 0;
  std::size_t length = 0;
};

inline CodePoint decode(std::string_view text, std::size_t k) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  const unsigned char c = byte(k);
  if (c < 0x80) return {c, 1};
  std::size_t n = 0;
  std::uint32_t v = 0, min = 0;
  if (c >= 0xc2 && c <= 0xdf) n = 2, v = c & 0x1fu, min = 0x80;
  else if (c >= 0xe0 && c <= 0xef) n = 3, v = c & 0x0fu, min = 0x800;
  else if (c >= 0xf0 && c <= 0xf4) n = 4, v = c & 0x07u, min = 0x10000;
  else return {};
  if (k + n > text.size()) return {};
  for (std::size_t i = 1; i < n; ++i) {
    const unsigned char d = byte(k + i);
    if ((d & 0xc0u) != 0x80u) return {};
    v = (v << 6) | (d & 0x3fu);
  }
  if (v < min || v > 0x10ffff || (v >= 0xd800 && v <= 0xdfff)) return {};
  return {v, n};
}

// Code points above ASCII that a line must not show raw: C1 controls, the line and
// paragraph separators, the bidirectional controls and the byte-order mark.
inline bool unsafe_code_point(std::uint32_t v) {
  return (v >= 0x80 && v <= 0x9f) || v == 0x2028 || v == 0x2029 || v == 0x061c || v == 0x200e || v == 0x200f ||
         (v >= 0x202a && v <= 0x202e) || (v >= 0x2066 && v <= 0x2069) || v == 0xfeff;
}

// Walks `text` code point by code point: ascii(c) for a byte < 0x80, other(cp, bytes)
// for a well-formed one above, broken(byte) for a byte that is not UTF-8. Stops
// before the code point that would pass max_bytes of input; true if it stopped early.
template <class Ascii, class Other, class Broken>
bool walk(std::string_view text, std::size_t max_bytes, Ascii ascii, Other other, Broken broken) {
  for (std::size_t k = 0; k < text.size();) {
    const CodePoint cp = decode(text, k);
    const std::size_t len = cp.length ? cp.length : 1;
    if (k + len > max_bytes) return true;
    if (cp.length == 0) broken(static_cast<unsigned char>(text[k]));
    else if (cp.value < 0x80) ascii(static_cast<char>(cp.value));
    else other(cp.value, text.substr(k, cp.length));
    k += len;
  }
  return false;
}

}  // namespace detail

// One line of a message, with the visible escapes above; cut after max_bytes of
// the input (at a code point), marked by "...".
inline std::string message(std::string_view text, std::size_t max_bytes = std::string_view::npos) {
  std::string out;
  out.reserve(text.size());
  const bool cut = detail::walk(
      text, max_bytes,
      [&](char c) {
        const auto u = static_cast<unsigned char>(c);
        if (u < 0x20 || u == 0x7f) out += fmt::format("\\x{:02x}", u);
        else out += c;
      },
      [&](std::uint32_t v, std::string_view bytes) {
        if (detail::unsafe_code_point(v)) out += fmt::format("\\u{:04x}", v);
        else out += bytes;
      },
      [&](unsigned char b) { out += fmt::format("\\x{:02x}", b); });
  if (cut) out += "...";
  return out;
}

// A path in a message.
inline std::string path(const std::filesystem::path& p) { return message(std::string_view(p.native())); }

// Text after `#` in a LAMMPS input deck. LAMMPS joins a line whose last printable
// character is `&` with the next one, and an odd number of triple quotes with the
// lines up to the closing ones, before it strips comments: `&` and `"` are shown as
// \x26 and \x22, besides message()'s escapes (no newline: the comment ends its line).
inline std::string lammps_comment(std::string_view text) {
  std::string out;
  for (char c : message(text)) {
    if (c == '&' || c == '"') out += fmt::format("\\x{:02x}", static_cast<unsigned char>(c));
    else out += c;
  }
  return out;
}

// A double-quoted LAMMPS argument. LAMMPS strings have no escapes, so what it must
// not read is shown: message()'s escapes, and `"`, `'`, `$`, `&`, `#` as \xNN.
inline std::string lammps_string(std::string_view text) {
  std::string out = "\"";
  for (char c : lammps_comment(text)) {
    if (c == '\'' || c == '$' || c == '#') out += fmt::format("\\x{:02x}", static_cast<unsigned char>(c));
    else out += c;
  }
  return out + "\"";
}

// A TOML basic string with its quotes: reads back as `text` (C0, DEL and the
// unsafe code points above as TOML's escapes). A byte that is not UTF-8 cannot be
// in a TOML file: it is written as the four characters \xNN (escaped backslash).
inline std::string toml_string(std::string_view text) {
  std::string out = "\"";
  detail::walk(
      text, std::string_view::npos,
      [&](char c) {
        switch (c) {
          case '"': out += "\\\""; break;
          case '\\': out += "\\\\"; break;
          case '\n': out += "\\n"; break;
          case '\t': out += "\\t"; break;
          case '\r': out += "\\r"; break;
          default: {
            const auto u = static_cast<unsigned char>(c);
            if (u < 0x20 || u == 0x7f) out += fmt::format("\\u{:04x}", u);
            else out += c;
          }
        }
      },
      [&](std::uint32_t v, std::string_view bytes) {
        if (detail::unsafe_code_point(v)) out += fmt::format("\\u{:04x}", v);
        else out += bytes;
      },
      [&](unsigned char b) { out += fmt::format("\\\\x{:02x}", b); });
  return out + "\"";
}

// Text after `#` in a TOML file: TOML allows no control character but tab in a
// comment, and a newline would end it: message()'s escapes.
inline std::string toml_comment(std::string_view text) { return message(text); }

// One CSV field: message()'s escapes (a row stays one line), then in double quotes,
// with `"` doubled, where it holds a comma or a quote, starts or ends with a space,
// or `always_quoted` (free text).
inline std::string csv_field(std::string_view text, bool always_quoted = false) {
  const std::string m = message(text);
  const bool quote = always_quoted || m.find_first_of(",\"") != std::string::npos ||
                     (!m.empty() && (m.front() == ' ' || m.back() == ' '));
  if (!quote) return m;
  std::string out = "\"";
  for (char c : m) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// HTML text, or an attribute's value in double quotes: & < > " ' as entities, and
// message()'s escapes for every control character but newline and tab (white space
// in HTML: a <pre> block of a file keeps its lines).
inline std::string html(std::string_view text) {
  std::string out;
  std::size_t from = 0;
  const auto add = [&](std::string_view part) {
    for (char c : message(part)) {
      switch (c) {
        case '&': out += "&amp;"; break;
        case '<': out += "&lt;"; break;
        case '>': out += "&gt;"; break;
        case '"': out += "&quot;"; break;
        case '\'': out += "&#39;"; break;
        default: out += c;
      }
    }
  };
  for (std::size_t k = 0; k < text.size(); ++k)
    if (text[k] == '\n' || text[k] == '\t') {
      add(text.substr(from, k - from));
      out += text[k];
      from = k + 1;
    }
  add(text.substr(from));
  return out;
}

// A double-quoted gnuplot string that reads back as `text`: gnuplot substitutes
// `backquoted` commands and @macros on the raw line, before it reads strings, so
// ` @ $ " \ and every control byte are written as octal escapes (\ooo), which
// gnuplot's double-quoted strings decode.
inline std::string gnuplot_string(std::string_view text) {
  std::string out = "\"";
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f || c == '`' || c == '@' || c == '$' || c == '"' || c == '\\' || c == '\'')
      out += fmt::format("\\{:03o}", u);
    else out += c;
  }
  return out + "\"";
}

}  // namespace shakedem::escape
