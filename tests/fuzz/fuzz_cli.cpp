// Fuzz target: the command line. The input, split at '\0' and '\n', is the
// argument words after "shakedem" (at most kMaxWords), run through
// shakedem::cli::run_program (apps/entry.hpp) with `interrupted` already set:
// every command parses and validates its options and files, then stops at its
// first check of the flag instead of simulating (exit 130).
//
// It runs in a scratch folder (emptied after every input) with SHAKEDEM_GNUPLOT
// naming a program that does not exist. The folder holds, for the command
// line to name: column.toml, bed.toml, collision.toml (the built-in
// scenarios), small_bed.toml (a bed of 6 grains) and measured.csv (measured
// onsets, for --experiment). Words holding '/' are refused, so that
// every path is a name inside the scratch folder (the fuzzer runs as whoever
// started it: an --out /somewhere would write there).
//
// Any exit code is an answer (0, 2 bad input, 3, 4 no gnuplot, 130) except 1,
// "internal error": an exception that is no ParameterError, SimulationError,
// ToolError or Cancelled. That, a crash, undefined behaviour, a leak or a
// hang is a finding.
//
// Left out, since they do long work before any check of the flag:
//   calibrate  simulates its check collision to the end without looking at
//              the flag (up to ~2e7 steps: --dt 5e-12 takes 2 s in Release,
//              minutes under the sanitizers);
//   --dt below kMinDt: `run` of a column looks at the flag when a row of
//              series.csv is due (output.interval_s / dt steps: 1e8 at
//              --dt 1e-12), the bed at its first settling check (settle_check_s
//              / dt steps), in run and onset;
//   --balls, --grains above kMaxGrains (each number of a list): the column or
//              the bed is built, filled and stepped before the first check
//              (the bed allows 1e7 grains; 30000 balls take 27 s here).
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "entry.hpp"
#include "fuzz_support.hpp"
#include "shakedem/io/scenario.hpp"

namespace {

constexpr std::size_t kMaxWords = 32;

const std::atomic<bool> kInterrupted{true};
int interrupted_code() { return 130; }

const char* const kSkipped[] = {"calibrate"};
constexpr double kMinDt = 1e-7;       // [s]
constexpr double kMaxGrains = 1000;

// The numbers of `value` ("1e-3" or "2,20,100"); those that do not parse are
// left to the program.
template <class F>
void for_each_number(const std::string& value, F&& f) {
  std::size_t at = 0;
  while (at <= value.size()) {
    const std::size_t comma = std::min(value.find(',', at), value.size());
    const std::string part = value.substr(at, comma - at);
    char* end = nullptr;
    const double v = std::strtod(part.c_str(), &end);
    if (!part.empty() && end == part.c_str() + part.size()) f(v);
    at = comma + 1;
  }
}

// Whether the words ask for the long work above (the values of --dt, --balls,
// --grains, given as "--opt VALUE" or "--opt=VALUE").
bool long_work(const std::vector<std::string>& words) {
  bool slow = false;
  for (std::size_t k = 1; k < words.size(); ++k) {
    const std::string& w = words[k];
    const std::size_t eq = w.find('=');
    const std::string name = w.substr(0, eq);
    if (name != "--dt" && name != "--balls" && name != "--grains") continue;
    const std::string value = eq != std::string::npos ? w.substr(eq + 1) : k + 1 < words.size() ? words[k + 1] : "";
    for_each_number(value, [&](double v) {
      if (name == "--dt" ? v < kMinDt : !(v <= kMaxGrains)) slow = true;
    });
  }
  return slow;
}

// The files every input finds in its folder.
void lay_inputs() {
  using shakedem_fuzz::write_bytes;
  static const std::string column = shakedem::to_toml(shakedem::default_scenario_of("column"));
  static const std::string bed = shakedem::to_toml(shakedem::default_scenario_of("bed"));
  static const std::string collision = shakedem::to_toml(shakedem::default_scenario_of("collision"));
  write_bytes("column.toml", column);
  write_bytes("bed.toml", bed);
  write_bytes("collision.toml", collision);
  write_bytes("small_bed.toml", "[bed]\ngrains = 6\nwidth_m = 0.04\nsettle_max_time_s = 1\ncompaction_periods = 0\n");
  write_bytes("measured.csv", "# fuzz\nballs,frequency_hz,critical_acceleration_m_s2,uncertainty_m_s2\n2,12.5,6.2,0.3\n20,9,3.2,\n");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> words{"shakedem"};
  std::string word;
  for (std::size_t k = 0; k <= size && words.size() <= kMaxWords; ++k) {
    const char c = k < size ? static_cast<char>(data[k]) : '\n';
    if (c == '\0' || c == '\n') {
      if (k < size || !word.empty()) words.push_back(word);  // a last newline ends the last word
      word.clear();
    } else {
      word += c;
    }
  }
  for (const std::string& w : words) {
    if (w.find('/') != std::string::npos) return -1;  // a path outside the scratch folder: not run
    for (const char* skipped : kSkipped)
      if (w == skipped) return -1;
  }
  if (long_work(words)) return -1;
  std::vector<const char*> argv;
  for (const std::string& w : words) argv.push_back(w.c_str());
  argv.push_back(nullptr);

  int code = 0;
  {
    const shakedem_fuzz::InScratch in;
    lay_inputs();
    code = shakedem::cli::run_program(static_cast<int>(words.size()), argv.data(), kInterrupted, interrupted_code);
  }
  if (code == 1) shakedem_fuzz::finding("exit code 1 (internal error)");
  return 0;
}
