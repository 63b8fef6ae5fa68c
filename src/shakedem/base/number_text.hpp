// Numbers for people (HTML reports, README tables): the shortest text that
// reads back to the same double (fmt's "{}", shortest round trip: 2e-06, not
// 1.9999999999999999e-06), or a result to the precision it is known to. The
// data files (CSV, JSON) keep 17 significant digits.
#pragma once

#include <charconv>
#include <cmath>
#include <string>
#include <string_view>
#include <system_error>

#include <fmt/format.h>

namespace shakedem {

// The shortest text that reads back to v; "" for NaN and infinities.
inline std::string shortest(double v) { return std::isfinite(v) ? fmt::format("{}", v) : ""; }

// A number's literal (JSON, TOML: "0.29999999999999999") in its shortest form
// ("0.3"); an integer literal, a word or a list unchanged.
inline std::string shortest_number_text(std::string_view text) {
  if (text.find_first_of(".eE") == std::string_view::npos) return std::string(text);
  double v = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || ptr != end || !std::isfinite(v)) return std::string(text);
  return shortest(v);
}

// v to the decimal place of the leading digit of its uncertainty u (the half
// width, or the width, of the interval it is known to lie in): 15.75 for
// u = 0.0625, 0.998 for u = 0.008. Without a usable u (not finite, <= 0, or
// below the 16th significant digit of v): shortest(v).
inline std::string to_precision(double v, double u) {
  if (!std::isfinite(v)) return "";
  if (!(std::isfinite(u) && u > 0.0)) return shortest(v);
  const int decimals = -static_cast<int>(std::floor(std::log10(u)));
  const int magnitude = v == 0.0 ? 0 : static_cast<int>(std::floor(std::log10(std::abs(v))));
  if (magnitude + decimals > 15) return shortest(v);
  if (decimals <= 0) return fmt::format("{:.0f}", v);
  return fmt::format("{:.{}f}", v, decimals);
}

}  // namespace shakedem
