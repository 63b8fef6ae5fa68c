// How many steps of dt make a duration: the rule every run and export shares.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace shakedem {

// The most steps one run may take: 10^12 steps are days of computing for the
// smallest column (some 10^7 steps/s) and years for a bed; a duration, an
// onset search or a Python step() asking for more is refused (issue 33), not
// left to run for decades.
inline constexpr std::int64_t kMaxRunSteps = 1'000'000'000'000;

// The steps of dt [s] in duration_s [s]: the nearest integer when the quotient
// lies within 1e-9 (relative) of it, so that a duration written as a multiple
// of dt is exactly that many steps, else its ceiling (the run covers the
// duration). -1 when the quotient is not in [0, 2^53] (NaN included): the
// caller names its key in the message.
inline std::int64_t steps_in(double duration_s, double dt_s) {
  const double q = duration_s / dt_s;
  if (!(q >= 0.0 && q <= 0x1p53)) return -1;
  const double r = std::nearbyint(q);
  return static_cast<std::int64_t>(std::abs(q - r) <= 1e-9 * std::max(1.0, r) ? r : std::ceil(q));
}

}  // namespace shakedem
