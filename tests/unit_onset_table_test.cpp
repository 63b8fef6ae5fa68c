// Onset tables (issue 3): the CSV a sweep writes reads back to the same
// numbers, bit for bit for finite values and NaN for missing ones (a resumed
// sweep must not change finished points), and rewriting what was read gives
// the same bytes. The JSON form writes null for missing values and 17
// significant digits, so it reads back bit for bit too.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_test_support.hpp"
#include "shakedem/io/onset_table.hpp"
#include "shakedem/io/record.hpp"

namespace {

using shakedem::OnsetResult;
using shakedem::OnsetRow;
using shakedem::Protocol;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::uint64_t bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

// Equal bit for bit, or both NaN.
::testing::AssertionResult same(double a, double b) {
  if ((std::isnan(a) && std::isnan(b)) || bits(a) == bits(b)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << a << " vs " << b << " (bits " << std::hex << bits(a) << " vs " << bits(b)
                                       << ")";
}

std::vector<OnsetRow> sample_rows() {
  std::vector<OnsetRow> rows;
  OnsetRow a;
  OnsetResult& r = a.result;
  r.balls = 2;
  r.amplitude_m = 1e-3;
  r.protocol = Protocol::ramp;
  r.detached = true;
  r.critical_frequency_hz = 15.743867556657365;
  r.critical_acceleration_m_s2 = 9.7854903281250021;
  r.gamma = 0.1 + 0.2;  // 0.30000000000000004
  r.bracket_low_hz = std::nextafter(15.7364783822722, 0.0);
  r.at_onset.detached = true;
  r.at_onset.time_s = 0.63533399999999995;
  r.at_onset.force_zero_time_s = 1.0 / 3.0;
  r.at_onset.phase_rad = 6.283185307179586;
  r.at_onset.plate_acceleration_m_s2 = -9.784170157376364;
  r.runs = 9;
  r.steps = 9'613'850'123LL;  // beyond 32 bits
  a.wall_time_s = 2.545525321;
  rows.push_back(a);

  OnsetRow b;  // no onset in range: every number missing
  b.result.balls = 20;
  b.result.amplitude_m = 6e-3;
  b.result.protocol = Protocol::paper;
  b.result.detached = false;
  b.result.runs = 3;
  b.result.steps = 1;
  b.result.note = "no separation up to fmax = 10 Hz, said \"the scan\", twice";
  b.wall_time_s = 2.2250738585072014e-308;  // the smallest normal double
  rows.push_back(b);

  OnsetRow c;
  c.result.balls = 1;
  c.result.amplitude_m = 6.2121e-4;
  c.result.protocol = Protocol::chirp;
  c.result.detached = true;
  c.result.critical_frequency_hz = 19.98;
  c.result.critical_acceleration_m_s2 = 1e300;
  c.result.gamma = -0.0;
  c.result.bracket_low_hz = 19.9;
  c.result.at_onset.time_s = 12.216087999999999;
  c.result.at_onset.force_zero_time_s = kNaN;  // partly missing
  c.result.note = "";
  rows.push_back(c);

  OnsetRow d;
  d.result.balls = 3;
  d.result.amplitude_m = 1e-3;
  d.result.protocol = Protocol::wiggle;
  rows.push_back(d);
  return rows;
}

void expect_same_rows(const std::vector<OnsetRow>& want, const std::vector<OnsetRow>& got) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t k = 0; k < want.size(); ++k) {
    SCOPED_TRACE("row " + std::to_string(k));
    const OnsetResult& w = want[k].result;
    const OnsetResult& g = got[k].result;
    EXPECT_EQ(g.balls, w.balls);
    EXPECT_TRUE(same(g.amplitude_m, w.amplitude_m));
    EXPECT_EQ(g.protocol, w.protocol);
    EXPECT_EQ(g.detached, w.detached);
    EXPECT_TRUE(same(g.critical_frequency_hz, w.critical_frequency_hz));
    EXPECT_TRUE(same(g.critical_acceleration_m_s2, w.critical_acceleration_m_s2));
    EXPECT_TRUE(same(g.gamma, w.gamma));
    EXPECT_TRUE(same(g.bracket_low_hz, w.bracket_low_hz));
    EXPECT_TRUE(same(g.at_onset.time_s, w.at_onset.time_s));
    EXPECT_TRUE(same(g.at_onset.force_zero_time_s, w.at_onset.force_zero_time_s));
    EXPECT_TRUE(same(g.at_onset.phase_rad, w.at_onset.phase_rad));
    EXPECT_TRUE(same(g.at_onset.plate_acceleration_m_s2, w.at_onset.plate_acceleration_m_s2));
    EXPECT_EQ(g.runs, w.runs);
    EXPECT_EQ(g.steps, w.steps);
    EXPECT_TRUE(same(got[k].wall_time_s, want[k].wall_time_s));
    EXPECT_EQ(g.note, w.note);
  }
}

TEST(OnsetTable, CsvRoundTripsBitForBit) {
  cli_test::ScratchDir dir;
  const auto rows = sample_rows();
  const std::string csv = shakedem::onset_csv(rows);
  cli_test::write_file(dir / "onset.csv", csv);
  const auto back = shakedem::read_onset_csv(dir / "onset.csv");
  expect_same_rows(rows, back);
  // Missing values are empty cells and read back as NaN.
  EXPECT_TRUE(std::isnan(back[1].result.critical_frequency_hz));
  EXPECT_TRUE(std::isnan(back[1].result.gamma));
  EXPECT_TRUE(std::isnan(back[2].result.at_onset.force_zero_time_s));
  // Rewriting what was read gives the same bytes (a resumed sweep keeps its rows).
  EXPECT_EQ(shakedem::onset_csv(back), csv);
}

TEST(OnsetTable, CsvHeaderHasTheContractColumns) {
  const std::string csv = shakedem::onset_csv({});
  const auto header = cli_test::split(cli_test::lines_of(csv).at(0), ',');
  const std::vector<std::string> first{"balls",
                                       "amplitude_m",
                                       "protocol",
                                       "detached",
                                       "critical_frequency_hz",
                                       "critical_acceleration_m_s2",
                                       "gamma"};
  ASSERT_GE(header.size(), first.size());
  for (std::size_t k = 0; k < first.size(); ++k) EXPECT_EQ(header[k], first[k]);
  // One row per point, as many cells as the header (the note is quoted).
  const std::string two = shakedem::onset_csv(sample_rows());
  EXPECT_EQ(cli_test::count_lines(two), 1 + 4);
}

// The file format to the byte: the header, a row (shortest numbers, "" for a
// missing one, the note quoted with its quotes doubled) and the JSON layout.
TEST(OnsetTable, BytesOfTheFormat) {
  const auto rows = sample_rows();
  const auto lines = cli_test::lines_of(shakedem::onset_csv(rows));
  EXPECT_EQ(lines.at(0),
            "balls,amplitude_m,protocol,detached,critical_frequency_hz,critical_acceleration_m_s2,gamma,bracket_low_hz,"
            "separation_time_s,force_zero_time_s,separation_phase_rad,plate_acceleration_m_s2,runs,steps,wall_time_s,"
            "note");
  EXPECT_EQ(lines.at(2),
            "20,0.006,paper,false,,,,,,,,,3,1,2.2250738585072014e-308,"
            "\"no separation up to fmax = 10 Hz, said \"\"the scan\"\", twice\"");
  EXPECT_EQ(lines.at(3), "1,0.00062121,chirp,true,19.98,1e+300,-0,19.9,12.216088,,,,0,0,0,\"\"");
  const std::string json = shakedem::onset_json(rows);
  EXPECT_EQ(json.rfind("[\n  {\"balls\": 2, \"amplitude_m\": 0.001, \"protocol\": \"ramp\", ", 0), 0u) << json;
  EXPECT_NE(json.find("\"note\": \"\"},\n  {\"balls\": 20, "), std::string::npos) << json;
  EXPECT_EQ(json.substr(json.size() - 6), "\"\"}\n]\n") << json;  // the last note is ""
  EXPECT_EQ(shakedem::onset_json({}), "[\n]\n");
}

TEST(Record, OneListGivesTheCsvAndTheJson) {
  shakedem::Record r;
  r.integer("n", -3).num("x_m", 0.1).num("missing", kNaN).boolean("ok", true).word("kind", "ramp")
      .word("odd", "a,b").text("note", "say \"hi\"");
  EXPECT_EQ(r.csv_header(), "n,x_m,missing,ok,kind,odd,note");
  EXPECT_EQ(r.csv_row(), "-3,0.1,,true,ramp,\"a,b\",\"say \"\"hi\"\"\"");
  EXPECT_EQ(r.json(), "{\"n\": -3, \"x_m\": 0.10000000000000001, \"missing\": null, \"ok\": true, \"kind\": \"ramp\", "
                      "\"odd\": \"a,b\", \"note\": \"say \\\"hi\\\"\"}");
  EXPECT_EQ(shakedem::json::array({"1", "{}"}), "[1,{}]");
  EXPECT_EQ(shakedem::json::array({}), "[]");
  EXPECT_EQ(shakedem::json::array({"1", "2"}, true), "[\n  1,\n  2\n]");
}

TEST(OnsetTable, ReadRefusesOtherFiles) {
  cli_test::ScratchDir dir;
  auto error_of = [&](const std::string& text) {
    cli_test::write_file(dir / "t.csv", text);
    try {
      (void)shakedem::read_onset_csv(dir / "t.csv");
    } catch (const shakedem::ParameterError& e) {
      return std::string(e.what());
    }
    return std::string("(no ParameterError)");
  };
  const std::string path = (dir / "t.csv").string();
  EXPECT_EQ(error_of("a,b,c\n1,2,3\n").rfind(path + ":1:", 0), 0u);
  const std::string header = cli_test::lines_of(shakedem::onset_csv({})).at(0);
  const std::string good = cli_test::lines_of(shakedem::onset_csv(sample_rows())).at(1);
  EXPECT_EQ(error_of(header + "\n" + good + "\n1,2,3\n").rfind(path + ":3:", 0), 0u);
  EXPECT_EQ(error_of(header + "\n" + good + "\n" + "2,0.001,rmp" + good.substr(good.find(",ramp") + 5) + "\n")
                .rfind(path + ":3:", 0),
            0u);
  // Issue 21, row 12: a row cut inside its quoted note is not a finished point.
  const std::string cut = good.substr(0, good.rfind(',') + 1) + "\"cut, inside the note";
  EXPECT_NE(error_of(header + "\n" + good + "\n" + cut + "\n").find(path + ":3: unreadable row (a quoted cell is not closed"),
            std::string::npos)
      << error_of(header + "\n" + good + "\n" + cut + "\n");
  EXPECT_EQ(error_of(header + "\n" + good + "\n").find("(no"), 0u);  // a good file is read
  try {
    (void)shakedem::read_onset_csv(dir / "missing.csv");
    ADD_FAILURE() << "missing file read";
  } catch (const shakedem::ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.csv"), std::string::npos) << e.what();
  }
}

TEST(OnsetTable, JsonHasTheKeysAndReadsBack) {
  const auto rows = sample_rows();
  const auto j = cli_test::parse_json(shakedem::onset_json(rows));
  ASSERT_TRUE(j.is_array());
  ASSERT_EQ(j.array().size(), rows.size());
  const auto& a = j.array()[0];
  EXPECT_EQ(a["balls"].number(), 2);
  EXPECT_EQ(a["protocol"].string(), "ramp");
  EXPECT_TRUE(a["detached"].boolean());
  EXPECT_TRUE(same(a["critical_frequency_hz"].number(), rows[0].result.critical_frequency_hz));
  EXPECT_TRUE(same(a["gamma"].number(), rows[0].result.gamma));
  EXPECT_TRUE(same(a["amplitude_m"].number(), rows[0].result.amplitude_m));
  EXPECT_TRUE(same(a["critical_acceleration_m_s2"].number(), rows[0].result.critical_acceleration_m_s2));
  EXPECT_TRUE(same(a["separation_time_s"].number(), rows[0].result.at_onset.time_s));
  EXPECT_EQ(a["steps"].number(), 9'613'850'123.0);
  const auto& b = j.array()[1];
  EXPECT_FALSE(b["detached"].boolean());
  for (const char* k : {"critical_frequency_hz", "critical_acceleration_m_s2", "gamma", "separation_time_s"})
    EXPECT_TRUE(b[k].is_null()) << k;
  EXPECT_EQ(b["note"].string(), rows[1].result.note);
}

}  // namespace
