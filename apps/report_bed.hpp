// A bed's folder as a report (apps/report_bed.cpp).
#pragma once

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "shakedem/io/plot.hpp"
#include "shakedem/io/scenario.hpp"

namespace shakedem::cli {

// DIR/index.html of a scenario experiment's folder (bed, collision): `title`,
// the figures, DIR/run.json's facts, DIR/scenario.toml and the names of its `tables`.
void write_folder_index(const std::filesystem::path& dir, const std::string& title, const std::vector<Figure>& figures,
                        const std::string& tables);
// The same for a bed's folder (its tables bed.csv, or bed_onset.csv and rigid_bed.csv).
void write_bed_index(const std::filesystem::path& dir, const std::string& title, const std::vector<Figure>& figures);

// Whether DIR is a bed's folder: scenario.toml with bed.csv or bed_onset.csv (and no column tables).
bool is_bed_folder(const std::filesystem::path& dir);

// A bed run's pictures, labelled from its scenario: bed_snapshots from
// DIR/bed_snapshots.csv (if it is there) and, if `movie` (and
// DIR/bed_movie.csv is there), DIR/bed_movie.gif, said on `out`.
std::vector<Figure> draw_bed_pictures(const std::filesystem::path& dir, const Scenario& s, bool movie, std::FILE* out);

// `plot DIR` for a bed folder: the figures again from its tables and
// scenario.toml, and index.html. ParameterError for a folder that is not one.
std::vector<Figure> plot_bed_folder(const std::filesystem::path& dir);

}  // namespace shakedem::cli
