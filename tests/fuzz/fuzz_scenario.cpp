// Fuzz target: the input as a scenario file's text, through the loader the
// program uses (io/scenario.hpp: parse_scenario, which load_scenario calls on
// the file's bytes), then what every command does next (use_experiment_defaults,
// finalize: the checks of the column, the bed and the collision).
//
// Expected: a ParameterError (bad input, exit 2 in the program). A finding:
// any other exception, a crash, undefined behaviour, a leak, a hang, or a
// scenario that finalize accepts whose TOML (what a run folder's
// scenario.toml holds) does not read back as the same scenario.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <string_view>

#include "fuzz_support.hpp"
#include "shakedem/base/error.hpp"
#include "shakedem/io/scenario.hpp"

namespace {

using shakedem_fuzz::finding;

// The program's own round trip: a finalized scenario written as TOML reads
// back, and writes the same TOML again.
void check_round_trip(const shakedem::Scenario& s) {
  const std::string first = shakedem::to_toml(s);
  std::string second;
  try {
    shakedem::Scenario again = shakedem::parse_scenario(first, s.source);
    shakedem::use_experiment_defaults(again);
    shakedem::finalize(again);
    second = shakedem::to_toml(again);
  } catch (const shakedem::ParameterError& e) {
    finding(std::string("to_toml of a valid scenario does not read back: ") + e.what() + "\n--- TOML ---\n" + first);
  }
  if (second != first) finding("to_toml -> parse_scenario -> to_toml differs:\n--- first ---\n" + first +
                               "\n--- second ---\n" + second);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    shakedem::Scenario s = shakedem::parse_scenario(text, "fuzz.toml");
    (void)shakedem::to_toml(s);  // also before validation (messages, reports)
    shakedem::use_experiment_defaults(s);
    shakedem::finalize(s);
    check_round_trip(s);
  } catch (const shakedem::ParameterError&) {
    // bad input, said as such
  } catch (const std::exception& e) {
    finding(std::string("unexpected exception: ") + e.what());
  }
  return 0;
}
