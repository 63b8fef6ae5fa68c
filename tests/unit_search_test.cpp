// The shared onset search (experiment/search.hpp) on a criterion with a known
// threshold: a run "crosses" at f >= f_star. The answer must be a bracket of
// width <= tolerance around f_star, with the run at hi kept; the scan's
// frequencies are min, min + step, ... (as the column's paper protocol and
// the bed's onset have always stepped); the ends of the range are reported.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "shakedem/experiment/search.hpp"

namespace {

using shakedem::ScanOutcome;
using shakedem::ScanRange;

struct Probe {
  double f_star;
  std::vector<double> visited;
  double operator()(double f) {
    visited.push_back(f);
    return f;  // the run's result: its frequency
  }
};

TEST(OnsetSearch, BracketsTheThresholdToTheTolerance) {
  Probe p{17.3, {}};
  const ScanRange range{10.0, 30.0, 2.0, 0.1};
  const auto r = shakedem::scan_then_bisect(
      range, [&](double f) { return p(f); }, [&](double f) { return f >= p.f_star; });
  ASSERT_EQ(r.outcome, ScanOutcome::found);
  EXPECT_LT(r.lo, 17.3);
  EXPECT_GE(r.hi, 17.3);
  EXPECT_LE(r.hi - r.lo, 0.1);
  ASSERT_TRUE(r.at_hi.has_value());
  EXPECT_EQ(*r.at_hi, r.hi);  // the run kept is the one at hi
  // Scan 10, 12, 14, 16, 18 (crosses), then bisect [16, 18] down to 2 / 2^5 = 0.0625: 5 more runs.
  const std::vector<double> scan(p.visited.begin(), p.visited.begin() + 5);
  EXPECT_EQ(scan, (std::vector<double>{10, 12, 14, 16, 18}));
  EXPECT_EQ(p.visited.size(), 10u);
}

TEST(OnsetSearch, ReportsTheEndsOfTheRange) {
  Probe p{5.0, {}};
  const ScanRange range{10.0, 15.0, 2.0, 0.1};
  auto crossed = [&](double f) { return f >= p.f_star; };
  const auto low = shakedem::scan_then_bisect(
      range, [&](double f) { return p(f); }, crossed);
  EXPECT_EQ(low.outcome, ScanOutcome::at_minimum);
  EXPECT_EQ(low.hi, 10.0);
  EXPECT_EQ(p.visited.size(), 1u);

  p = Probe{99.0, {}};
  const auto high = shakedem::scan_then_bisect(
      range, [&](double f) { return p(f); }, crossed);
  EXPECT_EQ(high.outcome, ScanOutcome::above_range);
  EXPECT_FALSE(high.at_hi.has_value());
  EXPECT_EQ(p.visited, (std::vector<double>{10, 12, 14, 15}));  // the last step clipped to max
}

TEST(OnsetSearch, AThresholdOnAScanPointIsItsUpperEnd) {
  Probe p{14.0, {}};
  const auto r = shakedem::scan_then_bisect(
      {10.0, 30.0, 2.0, 0.1}, [&](double f) { return p(f); }, [&](double f) { return f >= p.f_star; });
  ASSERT_EQ(r.outcome, ScanOutcome::found);
  EXPECT_EQ(r.hi, 14.0);  // hi only ever moves to frequencies that crossed
  EXPECT_GE(r.lo, 14.0 - 0.1);
}

TEST(OnsetSearch, ATolerancePastDoublePrecisionEndsAtNeighbouringDoubles) {
  Probe p{17.3, {}};
  const auto r = shakedem::scan_then_bisect({10.0, 30.0, 2.0, 0.0}, [&](double f) { return p(f); },
                                            [&](double f) { return f >= p.f_star; });
  ASSERT_EQ(r.outcome, ScanOutcome::found);
  EXPECT_EQ(std::nextafter(r.lo, r.hi), r.hi);  // nothing left to halve
  EXPECT_LT(p.visited.size(), 5u + 60u);        // a 2 Hz bracket halves to an ulp of 17 Hz in ~50 runs
}

TEST(OnsetSearch, AScanOfMoreThanTenThousandRunsIsRefused) {
  EXPECT_NO_THROW(shakedem::require_bounded_scan(6.0, 22.0, 0.5, "scan_step_hz"));
  EXPECT_THROW(shakedem::require_bounded_scan(6.0, 22.0, 1e-300, "scan_step_hz"), shakedem::ParameterError);
  EXPECT_THROW(shakedem::require_bounded_scan(6.0, 22.0, 16.0 / 10000.0, "scan_step_hz"), shakedem::ParameterError);
}

}  // namespace
