// Helpers of the scenario tests: the ParameterError a text gives, and to_toml
// without its source line.
#pragma once

#include <sstream>
#include <string>

#include "shakedem/io/scenario.hpp"

namespace scenario_test {

// The message of the ParameterError that parsing and finalizing `text` throws.
inline std::string error_of_parse(const std::string& text, const std::string& name = "test.toml") {
  try {
    shakedem::Scenario s = shakedem::parse_scenario(text, name);
    shakedem::finalize(s);
  } catch (const shakedem::ParameterError& e) {
    return e.what();
  }
  return "(no ParameterError)";
}

inline bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// to_toml without its "# source:" line (which names where the scenario came from).
inline std::string body(const std::string& toml) {
  std::istringstream in(toml);
  std::string line, out;
  while (std::getline(in, line))
    if (line.rfind("# source:", 0) != 0) out += line + "\n";
  return out;
}

}  // namespace scenario_test
