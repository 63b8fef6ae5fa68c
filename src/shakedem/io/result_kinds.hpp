// The kinds of result folder the commands write (base/result_folder.hpp):
// each with the names it writes at the top of its folder. A folder holds one
// kind; `plot DIR` redraws any of them (figures, plots/, index.html).
#pragma once

#include "shakedem/base/result_folder.hpp"

namespace shakedem {

// `run` of a column: the time series, snapshots, ParaView frames, figures.
inline const FolderKind kColumnRunFolder{
    "column run",
    {"scenario.toml", "series.csv", "frames.csv", "run.json", "checkpoint", "column.pvd", "column/", "index.html",
     "plots/", "run_heights.png", "run_heights.svg", "snapshots.png", "snapshots.svg"},
    true};

// `run` of a bed: its per-period table, ParaView frames, figure.
inline const FolderKind kBedRunFolder{
    "bed run",
    {"scenario.toml", "bed.csv", "run.json", "checkpoint", "bed.pvd", "bed/", "index.html", "plots/",
     "bed_periods.png", "bed_periods.svg", "bed_snapshots.csv", "bed_snapshots.png", "bed_snapshots.svg",
     "bed_movie.csv", "bed_movie.gif"},
    true};

// `run COLLISION.toml` and `collide --out`: one collision per impact speed.
inline const FolderKind kCollisionRunFolder{
    "collision run",
    {"scenario.toml", "collision.csv", "collision_theory.csv", "run.json", "checkpoint", "index.html", "plots/",
     "collision_restitution.png", "collision_restitution.svg"},
    true};

// `onset --scenario bed --out`: the runs of the search and its figure.
inline const FolderKind kBedOnsetFolder{
    "bed onset search",
    {"scenario.toml", "bed_onset.csv", "rigid_bed.csv", "run.json", "index.html", "plots/", "bed_onset.png",
     "bed_onset.svg"},
    true};

// `sweep`: onsets over sizes x amplitudes x protocols; points accumulate.
inline const FolderKind kSweepFolder{
    "sweep",
    {"scenario.toml", "onset.csv", "onset.json", "experiment.csv", "README.md", "index.html", "plots/",
     "onset_acceleration.png",
     "onset_acceleration.svg", "onset_gamma.png", "onset_gamma.svg"},
    false};

// `reproduce`: the paper's sweep, its illustrative column run (run/, a folder
// of its own), the report.
inline const FolderKind kReproduceFolder{
    "reproduce",
    {"scenario.toml", "onset.csv", "onset.json", "experiment.csv", "README.md", "reproduce.json", "run/",
     "index.html", "plots/", "onset_*", "run_heights.png", "run_heights.svg", "snapshots.png", "snapshots.svg"},
    false};

// `states`: the points of a grid past the onset; points accumulate.
inline const FolderKind kStatesFolder{
    "states grid",
    {"scenario.toml", "states_plan.txt", "published_boundaries.csv", "states.csv", "takeoff.csv", "profiles.csv",
     "fields/", "index.html", "plots/", "states_*"},
    false};

// `export lammps`: a deck, its data file, how to run it.
inline const FolderKind kLammpsExportFolder{"LAMMPS export", {"in.shakedem", "data.shakedem", "README.md"}, true};

// The bed cache (--cache-dir): shared by every command that settles a bed,
// no lock, no list: its files are named by their content's key.

}  // namespace shakedem
