// Numbers for people (issue 35): the shortest text that reads back to the same
// double, a literal of 17 digits shortened, and a result to the precision it is
// known to (the onset to its bisection's last bracket, in the Markdown table
// too).
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "shakedem/base/number_text.hpp"
#include "shakedem/base/parse.hpp"
#include "shakedem/io/onset_table.hpp"

namespace {

using namespace shakedem;

TEST(NumberText, ShortestReadsBackToTheSameDouble) {
  EXPECT_EQ(shortest(2e-06), "2e-06");
  EXPECT_EQ(shortest(0.1 + 0.2), "0.30000000000000004");  // shortest, not rounded
  EXPECT_EQ(shortest(0.0125), "0.0125");
  EXPECT_EQ(shortest(NAN), "");
  for (double v : {2e-06, 0.1 + 0.2, 1.0 / 3.0, 9.81, 1e300, -4.9e-324})
    EXPECT_EQ(parse_double(shortest(v)), v) << shortest(v);
}

TEST(NumberText, LiteralsOfSeventeenDigitsAreShortened) {
  EXPECT_EQ(shortest_number_text("1.9999999999999999e-06"), "2e-06");
  EXPECT_EQ(shortest_number_text("0.29999999999999999"), "0.3");
  EXPECT_EQ(shortest_number_text("150000"), "150000");  // integers as they are
  EXPECT_EQ(shortest_number_text("b6927d5"), "b6927d5");
  EXPECT_EQ(shortest_number_text("results/cache/bed.ckpt"), "results/cache/bed.ckpt");
  EXPECT_EQ(shortest_number_text("1.5 m"), "1.5 m");
}

TEST(NumberText, ToPrecisionShowsTheLeadingDigitOfTheUncertainty) {
  EXPECT_EQ(to_precision(15.75, 0.0625), "15.75");
  EXPECT_EQ(to_precision(0.9982787937799098, 0.0079), "0.998");
  EXPECT_EQ(to_precision(1234.4, 50), "1234");  // whole units at least
  EXPECT_EQ(to_precision(0.1, 0), "0.1");       // no uncertainty: shortest
  EXPECT_EQ(to_precision(0.1, NAN), "0.1");
  EXPECT_EQ(to_precision(1.0 / 3.0, 1e-30), shortest(1.0 / 3.0));
}

TEST(NumberText, OnsetTablesGiveTheOnsetToItsBracket) {
  OnsetRow row;
  OnsetResult& r = row.result;
  r.balls = 2, r.amplitude_m = 1e-3, r.detached = true;
  r.critical_frequency_hz = 15.84238988179289, r.bracket_low_hz = 15.566527371413413;  // 0.28 Hz wide
  r.critical_acceleration_m_s2 = 9.908345249999998, r.gamma = 1.0100249999999997;
  r.at_onset.time_s = 0.629881;
  const OnsetText t = onset_text(r);
  EXPECT_EQ(t.frequency_hz, "15.8");
  EXPECT_EQ(t.acceleration_m_s2, "9.9");  // A w^2 at the bracket's low end: 0.34 below
  EXPECT_EQ(t.gamma, "1.01");
  EXPECT_NE(onset_markdown_table({row}).find("| 2 | 1 | ramp | 15.8 | 9.9 | 1.01 | 0.6299 |"), std::string::npos)
      << onset_markdown_table({row});
  r.bracket_low_hz = NAN;  // no bracket: fixed decimals
  EXPECT_EQ(onset_text(r).frequency_hz, "15.842");
  EXPECT_EQ(onset_text(r).gamma, "1.0100");
}

}  // namespace
