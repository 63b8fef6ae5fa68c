// A collision experiment's folder as a report (apps/report_collision.cpp).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "shakedem/io/plot.hpp"
#include "shakedem/io/scenario.hpp"

namespace shakedem::cli {

// The title of a collision folder's report.
std::string collision_title(const Scenario& s);

// DIR/index.html of a collision folder: the title, the figures, run.json's
// facts, scenario.toml, the tables.
void write_collision_index(const std::filesystem::path& dir, const Scenario& s, const std::vector<Figure>& figures);

// Whether DIR is a collision's folder: scenario.toml with collision.csv.
bool is_collision_folder(const std::filesystem::path& dir);

// `plot DIR` for a collision folder: the figure again from collision.csv,
// collision_theory.csv (the theory's curve, computed from scenario.toml when
// the file is missing; no simulation) and index.html.
std::vector<Figure> plot_collision_folder(const std::filesystem::path& dir);

}  // namespace shakedem::cli
