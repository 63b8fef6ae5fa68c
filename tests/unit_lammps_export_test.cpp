// io/lammps_export.cpp's drives: every row of geometry/drive.hpp's table is
// written out as its own motion (a row added there without a mapping in the
// export fails here instead of being exported as another drive).
#include <string>

#include <gtest/gtest.h>

#include "shakedem/geometry/drive.hpp"
#include "shakedem/io/lammps_export.hpp"
#include "shakedem/io/scenario.hpp"

namespace {

using shakedem::Drive;
using shakedem::DriveSpec;
using shakedem::kDrives;

// The deck's plate position variable, "variable shk_s equal ...".
std::string plate_motion(const std::string& input) {
  const std::string key = "variable shk_s equal ";
  const auto at = input.find(key);
  if (at == std::string::npos) return {};
  return input.substr(at + key.size(), input.find('\n', at) - at - key.size());
}

TEST(LammpsExport, EveryDriveOfTheTableIsWrittenAsItsOwnMotion) {
  const shakedem::Scenario s = shakedem::default_scenario();
  for (const auto& row : kDrives) {
    DriveSpec spec;
    spec.kind = std::string(row.keyword);
    spec.amplitude_m = 2e-4;
    spec.frequency_hz = 20;
    if (row.chirped) spec.chirp_rate_hz_s = 5;
    const shakedem::LammpsDeck deck = shakedem::lammps_column_deck(s, Drive(spec), 0.01);
    const std::string m = plate_motion(deck.input);
    SCOPED_TRACE(spec.kind + ": " + m);
    if (spec.kind == "none") {
      EXPECT_EQ(m, "0");
    } else if (spec.kind == "wiggle") {
      EXPECT_NE(m.find("0.0002*(1-cos(2*PI*20*v_shk_t))"), std::string::npos);
    } else if (spec.kind == "sinusoid") {
      EXPECT_NE(m.find("0.0002*cos(2*PI*20*v_shk_t)"), std::string::npos);
    } else if (spec.kind == "chirp") {
      EXPECT_NE(m.find("0.0002*cos(2*PI*(20*v_shk_t+0.5*5*v_shk_t^2))"), std::string::npos);
    } else {
      ADD_FAILURE() << "a drive this test does not know: say here what its deck must contain";
    }
  }
}

}  // namespace
