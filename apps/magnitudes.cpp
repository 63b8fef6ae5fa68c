// Values far outside a laboratory's range: one warning line each on stderr,
// before a long run, naming the option or key, the value with its unit and the
// likely mistake. They wait until the command has checked all its input
// (say_magnitude_warnings, where the simulating starts), so that a refusal
// (exit 2) stays the one line it is. The run goes on (a 1 m stroke or a 10 m box is not wrong,
// only rare); what cannot work is refused by the bounds (option_bounds.cpp).
#include <cmath>
#include <numbers>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "commands.hpp"
#include "shakedem/base/escape.hpp"
#include "shakedem/io/point_pool.hpp"

namespace shakedem::cli {

namespace {

// The limits and their reasons. Laboratory shakers (electrodynamic or
// mechanical) have strokes of micrometres to a few centimetres, run from a
// few hertz to a few kilohertz and reach tens of g; granular experiments use
// grains from powders to a few centimetres, in containers of centimetres to
// a metre. Each limit sits about ten times beyond that, where a value is
// more likely typed in millimetres (or rad/s) than meant.
struct Limit {
  double above;
  const char* unit;
  const char* beyond;   // the range it leaves
  const char* mistake;  // the likely mistake
};
constexpr Limit kAmplitudeLimit{0.1, "m", "a laboratory shaker's stroke (um to cm)",
                                "did you mean millimetres? 1 m = 1000 mm"};
constexpr Limit kRadiusLimit{0.1, "m", "a laboratory grain's radius (um to cm)",
                             "did you mean millimetres? 1 m = 1000 mm"};
constexpr Limit kBoxLimit{10.0, "m", "a laboratory container (cm to 1 m)",
                          "did you mean millimetres or centimetres? 1 m = 100 cm = 1000 mm"};
constexpr Limit kGammaLimit{100.0, "", "a laboratory shaker's acceleration (a few tens of g)",
                            "is the amplitude in millimetres, or the frequency in rad/s? f [Hz] = w / (2 pi)"};
constexpr Limit kFrequencyLimit{1e4, "Hz", "a laboratory shaker's frequency (Hz to a few kHz)",
                                "is it in rad/s? f [Hz] = w / (2 pi)"};

const Limit& limit_of(Magnitude m) {
  switch (m) {
    case Magnitude::amplitude: return kAmplitudeLimit;
    case Magnitude::radius: return kRadiusLimit;
    case Magnitude::box: return kBoxLimit;
    case Magnitude::gamma: return kGammaLimit;
    case Magnitude::frequency: return kFrequencyLimit;
  }
  return kAmplitudeLimit;
}

// The names warned in this command (one line each, however often checked) and
// the lines not yet said.
struct Warnings {
  std::mutex mutex;
  std::set<std::string> names;
  std::vector<std::string> pending;
};
Warnings& warnings() {
  static Warnings w;
  return w;
}

}  // namespace

void warn_magnitude(std::string_view name, double value, Magnitude what) {
  const Limit& l = limit_of(what);
  Warnings& w = warnings();
  const std::lock_guard lock(w.mutex);
  if (!(std::isfinite(value) && value > l.above) || !w.names.insert(std::string(name)).second) return;
  const char* space = *l.unit ? " " : "";
  w.pending.push_back(fmt::format("shakedem: warning: {} = {:g}{}{}, more than {:g}{}{}: far beyond {}; {} (the run "
                                  "goes on)\n",
                                  escape::message(std::string(name)), value, space, l.unit, l.above, space, l.unit,
                                  l.beyond, l.mistake));
}

void say_magnitude_warnings() {
  Warnings& w = warnings();
  const std::lock_guard lock(w.mutex);
  if (!is_cluster_worker())  // under mpirun: rank 0 says them
    for (const std::string& line : w.pending) fmt::print(stderr, "{}", line);
  w.pending.clear();
}

void forget_magnitude_warnings() {
  Warnings& w = warnings();
  const std::lock_guard lock(w.mutex);
  w.names.clear();
  w.pending.clear();
}

void warn_gamma(std::string_view amplitude_name, double amplitude_m, std::string_view frequency_name, double f_hz,
                double g_m_s2) {
  // An amplitude or frequency warned already is the cause: one line says it.
  {
    Warnings& w = warnings();
    const std::lock_guard lock(w.mutex);
    if (w.names.count(std::string(amplitude_name)) || w.names.count(std::string(frequency_name))) return;
  }
  const double w = 2.0 * std::numbers::pi * f_hz;
  warn_magnitude(fmt::format("Gamma = A w^2 / g (A: {} = {:g} m, f: {} = {:g} Hz)", amplitude_name, amplitude_m,
                             frequency_name, f_hz),
                 amplitude_m * w * w / g_m_s2, Magnitude::gamma);
}

}  // namespace shakedem::cli
