// The measured-onsets file (--experiment): the documented columns in any
// order, comments, an optional uncertainty; every error names the file, the
// line and the column. The numbers below are made up for the test: they are
// not measurements.
#include <cmath>

#include <gtest/gtest.h>

#include "shakedem/base/error.hpp"
#include "shakedem/io/experiment_data.hpp"

namespace {

using shakedem::ExperimentData;
using shakedem::parse_experiment_csv;

std::string error_of(const std::string& text) {
  try {
    (void)parse_experiment_csv(text, "m.csv");
  } catch (const shakedem::ParameterError& e) {
    return e.what();
  }
  return "";
}

TEST(ExperimentData, ReadsTheDocumentedColumns) {
  const ExperimentData d = parse_experiment_csv(
      "# source: a test, not a measurement\n"
      "\n"
      "balls,frequency_hz,critical_acceleration_m_s2,uncertainty_m_s2\n"
      "2,10.5,9.1,0.3\n"
      "20, 12 ,8.25,\n",
      "m.csv");
  ASSERT_EQ(d.points.size(), 2u);
  EXPECT_EQ(d.comments, (std::vector<std::string>{"source: a test, not a measurement"}));
  EXPECT_EQ(d.points[0].balls, 2);
  EXPECT_EQ(d.points[0].frequency_hz, 10.5);
  EXPECT_EQ(d.points[0].critical_acceleration_m_s2, 9.1);
  EXPECT_EQ(d.points[0].uncertainty_m_s2, 0.3);
  EXPECT_EQ(d.points[0].line, 4);
  EXPECT_EQ(d.points[1].balls, 20);
  EXPECT_EQ(d.points[1].frequency_hz, 12.0);
  EXPECT_TRUE(std::isnan(d.points[1].uncertainty_m_s2));
}

TEST(ExperimentData, ColumnsInAnyOrderWithoutUncertaintyCrlfAndBom) {
  const ExperimentData d = parse_experiment_csv(
      "\xEF\xBB\xBF"
      "critical_acceleration_m_s2,balls,frequency_hz\r\n7.5,2,9\r\n",
      "m.csv");
  ASSERT_EQ(d.points.size(), 1u);
  EXPECT_EQ(d.points[0].balls, 2);
  EXPECT_EQ(d.points[0].frequency_hz, 9.0);
  EXPECT_EQ(d.points[0].critical_acceleration_m_s2, 7.5);
  EXPECT_TRUE(std::isnan(d.points[0].uncertainty_m_s2));
}

TEST(ExperimentData, ErrorsNameFileLineAndColumn) {
  const std::string header = "balls,frequency_hz,critical_acceleration_m_s2,uncertainty_m_s2\n";
  struct Case {
    std::string text, expected;
  };
  for (const Case& c : std::vector<Case>{
           {header + "2,abc,9,\n", "m.csv:2: column 2 (frequency_hz) = \"abc\": must be a number in Hz"},
           {header + "2,10,9,0.1\n2,-1,9,\n", "m.csv:3: column 2 (frequency_hz) = \"-1\""},
           {header + "0,10,9,\n", "m.csv:2: column 1 (balls) = \"0\": must be an integer >= 1"},
           {header + "2.5,10,9,\n", "m.csv:2: column 1 (balls) = \"2.5\""},
           {header + "2,10,nan,\n", "m.csv:2: column 3 (critical_acceleration_m_s2) = \"nan\""},
           {header + "2,10,9,-0.2\n", "m.csv:2: column 4 (uncertainty_m_s2) = \"-0.2\""},
           {header + "2,10,9x,\n", "m.csv:2: column 3 (critical_acceleration_m_s2) = \"9x\""},
           {header + "2,10\n", "m.csv:2: 2 columns, the header has 4"},
           {"balls,frequency,critical_acceleration_m_s2\n", "m.csv:1: column 2 = \"frequency\": unknown column"},
           {"balls,critical_acceleration_m_s2\n2,9\n", "m.csv:1: header: column \"frequency_hz\" is missing"},
           {"balls,balls,frequency_hz,critical_acceleration_m_s2\n", "m.csv:1: column 2 = \"balls\": given twice"},
           {"# only a comment\n", "m.csv: no header line"},
           {header, "m.csv: no data rows"},
       }) {
    const std::string err = error_of(c.text);
    EXPECT_EQ(err.rfind(c.expected, 0), 0u) << "got: " << err << "\nexpected: " << c.expected;
  }
}

TEST(ExperimentData, MissingFileIsNamed) {
  try {
    (void)shakedem::read_experiment_csv("/nonexistent/measured.csv");
    FAIL();
  } catch (const shakedem::ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("--experiment = /nonexistent/measured.csv"), std::string::npos) << e.what();
  }
}

TEST(ExperimentData, NormalizedCopyReadsBackTheSame) {
  const ExperimentData d = parse_experiment_csv(
      "# from a test\nfrequency_hz,balls,critical_acceleration_m_s2\n10.25,2,9.125\n", "m.csv");
  const std::string copy = shakedem::experiment_csv(d);
  const ExperimentData back = parse_experiment_csv(copy, "copy.csv");
  ASSERT_EQ(back.points.size(), 1u);
  EXPECT_EQ(back.points[0].frequency_hz, 10.25);
  EXPECT_EQ(back.points[0].critical_acceleration_m_s2, 9.125);
  EXPECT_EQ(back.points[0].balls, 2);
  // The copy says where it came from, once, also when copied again.
  const std::string again = shakedem::experiment_csv(back);
  EXPECT_EQ(again.find("copied by shakedem from copy.csv"), again.rfind("copied by shakedem"));
  EXPECT_NE(again.find("# from a test"), std::string::npos);
}

}  // namespace
