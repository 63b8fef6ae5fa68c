// Errors of the two kinds a user meets.
//
// ParameterError: bad input. The message names the key, the value, its unit and
// what is allowed, e.g. "plate.frequency_hz = -3 Hz: must be > 0". Programs map
// it to exit code 2.
// SimulationError: the run itself went wrong (NaN, runaway overlap). The
// message is a diagnostic with the time step, the particle and the numbers.
// OutputError: a result could not be written (exit code 2).
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "shakedem/base/escape.hpp"

namespace shakedem {

class ParameterError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// OutputError: a result could not be written (the disk full, a file too
// large, no permission). The message names the file and the system's reason;
// programs map it to exit code 2 (an unusable environment), and the results
// finished before stay as they were.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Text a user typed, for a message: escape::message's visible escapes (control
// characters, DEL, C1, U+2028/U+2029, broken UTF-8), cut after 200 bytes (a message
// is one line, whatever the input).
inline std::string escaped(std::string_view text) { return escape::message(text, 200); }

// "key = value unit: allowed". `unit` may be empty for dimensionless values.
inline std::string parameter_message(std::string_view key, double value, std::string_view unit,
                                     std::string_view allowed) {
  if (unit.empty()) return fmt::format("{} = {:g}: {}", key, value, allowed);
  return fmt::format("{} = {:g} {}: {}", key, value, unit, allowed);
}

// Keyword-valued parameters: "normal = hertz_brilian: must be one of hertz_brilliantov, linear_dashpot".
[[noreturn]] inline void keyword_fail(std::string_view key, std::string_view value, std::string_view allowed) {
  throw ParameterError(fmt::format("{} = {}: {}", key, escaped(value), allowed));
}

[[noreturn]] inline void parameter_fail(std::string_view key, double value, std::string_view unit,
                                        std::string_view allowed) {
  throw ParameterError(parameter_message(key, value, unit, allowed));
}

// The common checks. NaN fails all of them (comparisons with NaN are false).
inline void require_positive(std::string_view key, double value, std::string_view unit) {
  if (!(value > 0.0) || !std::isfinite(value)) parameter_fail(key, value, unit, "must be finite and > 0");
}
inline void require_non_negative(std::string_view key, double value, std::string_view unit) {
  if (!(value >= 0.0) || !std::isfinite(value)) parameter_fail(key, value, unit, "must be finite and >= 0");
}
inline void require_finite(std::string_view key, double value, std::string_view unit) {
  if (!std::isfinite(value)) parameter_fail(key, value, unit, "must be finite");
}
// lo < value < hi (open interval).
inline void require_open_range(std::string_view key, double value, std::string_view unit, double lo, double hi) {
  if (!(value > lo && value < hi))
    parameter_fail(key, value, unit, fmt::format("must be in the open interval ({:g}, {:g})", lo, hi));
}

}  // namespace shakedem
