// Scenarios: plain data describing one experiment (column, bed, collision)
// and how to probe it, read from TOML. Every key carries its unit in its name (_m, _s, _hz, _pa,
// _kg_m3, _kg_s, _m_s2, _n_m); dimensionless keys have none. Unknown sections
// and keys are errors that list the valid ones.
//
// The built-in default (default_scenario(), also examples/paper.toml) is the
// paper's Table 1 with the dissipation read as A_d = 3e-6 s (docs/model.md).
#pragma once

#include <filesystem>
#include <string>

#include "shakedem/experiment/scenario.hpp"

namespace shakedem {

Scenario default_scenario();
// The default bed (experiment/bed/bed.hpp, default_bed_model) as a scenario.
Scenario default_bed_scenario();
// The default collision: the column's grains, laws and integrator, dt from
// collision.steps_per_contact (integrator.dt_s = 0), one impact speed.
Scenario default_collision_scenario();
// The default of an experiment by keyword (column, bed, collision); ParameterError otherwise.
Scenario default_scenario_of(std::string_view experiment);
// A column scenario turned into a bed (--scenario bed): integrator.dt_s, when
// the file did not set it, becomes the bed's default.
void use_experiment_defaults(Scenario& s);

// Reads a TOML scenario on top of the defaults. Throws ParameterError for a
// missing file, broken TOML (with line and column), a wrong type, an unknown
// section or key, or an invalid value.
// A scenario is a small TOML file: at most this many bytes [B].
inline constexpr std::int64_t kMaxScenarioBytes = 1 << 20;
Scenario load_scenario(const std::filesystem::path& path);
Scenario parse_scenario(std::string_view toml_text, const std::string& source_name);

// Converts a restitution given at a reference speed into A_d, and validates
// the whole scenario (laws, grains, drive range). Call after overrides.
void finalize(Scenario& s);

// The scenario as TOML with every key (for reports and reproducibility).
std::string to_toml(const Scenario& s);

// What a rerun into a result folder must find again: to_toml without the source line
// (where the file lay) and without [integrator] threads and pair_search (they change the
// speed, never the numbers), also against a folder written before they were keys.
std::string scenario_fingerprint(const Scenario& s);

}  // namespace shakedem
