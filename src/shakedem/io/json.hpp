// A minimal JSON object writer (flat or nested objects of numbers, strings,
// booleans and null; arrays of rendered values). Non-finite numbers are written
// as null, as JSON has no NaN. Numbers keep 17 significant digits, so they read
// back bit for bit.
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

namespace shakedem::json {

inline std::string quote(std::string_view s) {
  std::string out = "\"";
  for (char ch : s) {
    switch (ch) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(ch) < 0x20) out += fmt::format("\\u{:04x}", ch);
        else out += ch;
    }
  }
  return out + "\"";
}

inline std::string number(double v) { return std::isfinite(v) ? fmt::format("{:.17g}", v) : "null"; }

// An array of pre-rendered values: "[a,b]"; one_per_line: "[\n  a,\n  b\n]" (empty: "[\n]").
inline std::string array(const std::vector<std::string>& values, bool one_per_line = false) {
  std::string out = one_per_line ? "[\n" : "[";
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (one_per_line) out += "  " + values[k] + (k + 1 < values.size() ? ",\n" : "\n");
    else out += (k ? "," : "") + values[k];
  }
  return out + "]";
}

class Object {
 public:
  Object& num(std::string_view key, double v) { return raw(key, number(v)); }
  Object& num(std::string_view key, std::optional<double> v) { return raw(key, v ? number(*v) : "null"); }
  Object& integer(std::string_view key, long long v) { return raw(key, fmt::format("{}", v)); }
  Object& str(std::string_view key, std::string_view v) { return raw(key, quote(v)); }
  Object& boolean(std::string_view key, bool v) { return raw(key, v ? "true" : "false"); }
  Object& null(std::string_view key) { return raw(key, "null"); }
  Object& object(std::string_view key, const Object& o) { return raw(key, o.str()); }
  // A pre-rendered JSON value (array, object).
  Object& raw(std::string_view key, std::string_view value) {
    body_ += body_.empty() ? "" : ", ";
    body_ += quote(key);
    body_ += ": ";
    body_ += value;
    return *this;
  }
  std::string str() const { return "{" + body_ + "}"; }

 private:
  std::string body_;
};

}  // namespace shakedem::json
