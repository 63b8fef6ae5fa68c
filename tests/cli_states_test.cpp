// `shakedem states` as a user runs it: the tables, a rerun that keeps the
// finished points, the same rows whatever --jobs, and bad input (exit 2).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "cli_test_support.hpp"
#include "figure_test_support.hpp"
#include "vtk_test_support.hpp"

namespace {

namespace fs = std::filesystem;
using cli_test::read_file;
using cli_test::ScratchDir;

const std::vector<std::string> kShort{"states", "--balls", "2", "--frequency", "40", "--ramp-periods", "2",
                                      "--transient-periods", "4", "--observe-periods", "8", "--no-figures"};

std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

// A table's rows without their last field (the wall time).
std::vector<std::string> rows_without_wall_time(const std::string& csv) {
  std::vector<std::string> out;
  for (const std::string& line : cli_test::lines_of(csv)) out.push_back(line.substr(0, line.rfind(',')));
  return out;
}

// `states` on the default bed made small (30 discs of d = 1 cm on a floor of 5 cm: 6
// layers, written to DIR/bed.toml), 2 + 4 + 8 periods a point, into `out`, with `args`
// (the grid); the settled bed cached in DIR/cache.
cli_test::Result small_bed_states(const ScratchDir& dir, const fs::path& out, const std::vector<std::string>& args) {
  const auto printed = cli_test::run({"scenario", "bed"}, dir.path());
  EXPECT_EQ(printed.code, 0) << printed.err;
  std::string toml;
  for (const std::string& line : cli_test::lines_of(printed.out))
    toml += (line.starts_with("grains = ")    ? std::string("grains = 30")
             : line.starts_with("width_m = ") ? std::string("width_m = 0.05")
                                              : line) +
            "\n";
  cli_test::write_file(dir / "bed.toml", toml);
  return cli_test::run(with({"states", (dir / "bed.toml").string(), "--ramp-periods", "2", "--transient-periods", "4",
                             "--observe-periods", "8", "--cache-dir", (dir / "cache").string(), "--out", out.string()},
                            args),
                       dir.path());
}

// The rows' extent of a column of states.csv.
std::pair<double, double> extent_of(const fs::path& csv, const std::string& column) {
  const auto rows = cli_test::lines_of(read_file(csv));
  const auto header = cli_test::split(rows.at(0), ',');
  const auto i = static_cast<std::size_t>(std::find(header.begin(), header.end(), column) - header.begin());
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t k = 1; k < rows.size(); ++k) {
    const double v = std::stod(cli_test::split(rows[k], ',').at(i));
    lo = std::min(lo, v), hi = std::max(hi, v);
  }
  return {lo, hi};
}

// The state diagram fits the grid that was computed and shows every published
// threshold: the vertical axis's tics within the grid's extent of `y_column`, padded
// by a tenth of it (of the value, for one); every point and every published line
// strictly inside the frame, none on it; each row of published_boundaries.csv named
// in the key by its label, its line in a colour of its own, over the whole height
// (no depths given), and a line at the Gamma of an earlier one dashed over it.
void expect_diagram_fits_the_grid(const fs::path& dir, const std::string& y_column) {
  const auto [y_lo, y_hi] = extent_of(dir / "states.csv", y_column);
  const figure_test::SvgPlot svg = figure_test::read_gnuplot_svg(read_file(dir / "states_diagram.svg"));
  ASSERT_GT(svg.right - svg.left, 100);
  ASSERT_GT(svg.bottom - svg.top, 100);
  const double pad = 1e-9 * std::abs(y_hi) + (y_hi > y_lo ? 0.1 * (y_hi - y_lo) : 0.1 * std::abs(y_lo));
  ASSERT_GE(svg.yticks.size(), 2u);
  for (double t : svg.yticks) {
    EXPECT_GE(t, y_lo - pad) << y_column << " from " << y_lo << " to " << y_hi;
    EXPECT_LE(t, y_hi + pad) << y_column << " from " << y_lo << " to " << y_hi;
  }
  int inside = 0;
  for (const auto& [x, y] : svg.points) {
    if (y < svg.top - 1 || y > svg.bottom + 1) continue;  // the key's samples, below the frame
    ++inside;
    EXPECT_GT(x, svg.left + 2);
    EXPECT_LT(x, svg.right - 2);
    EXPECT_GT(y, svg.top + 2);
    EXPECT_LT(y, svg.bottom - 2);
  }
  EXPECT_GT(inside, 0);
  const auto published = cli_test::lines_of(read_file(dir / "published_boundaries.csv"));
  std::vector<std::pair<double, figure_test::SvgSegment>> drawn;  // each line's Gamma and segment
  for (std::size_t k = 1; k < published.size(); ++k) {
    const auto f = cli_test::split(published[k], ',');
    const std::string& label = f.at(0);
    const auto it = std::find_if(svg.plots.begin(), svg.plots.end(), [&](const auto& p) { return p.first == label; });
    ASSERT_NE(it, svg.plots.end()) << "the key does not name \"" << label << "\"";
    const figure_test::SvgSegment& line = it->second;
    EXPECT_EQ(line.x0, line.x1) << label;  // vertical
    EXPECT_GT(line.x0, svg.left + 2) << label;
    EXPECT_LT(line.x0, svg.right - 2) << label;
    if (f.at(4).empty() && f.at(5).empty()) {
      EXPECT_NEAR(std::min(line.y0, line.y1), svg.top, 1) << label;
      EXPECT_NEAR(std::max(line.y0, line.y1), svg.bottom, 1) << label;
    }
    const double gamma = std::stod(f.at(2));
    bool coincident = false;
    for (const auto& [g, earlier] : drawn) {
      EXPECT_NE(earlier.stroke, line.stroke) << label;
      if (g != gamma) continue;
      coincident = true;
      EXPECT_EQ(earlier.x0, line.x0) << label;
    }
    if (coincident) {
      EXPECT_FALSE(line.dasharray.empty()) << label << ": drawn solid over a line at its Gamma";
    }
    drawn.push_back({gamma, line});
  }
  EXPECT_EQ(drawn.size(), published.size() - 1);
}

TEST(CliStates, WritesTheTablesAndKeepsFinishedPoints) {
  ScratchDir dir;
  const fs::path out = dir / "st";
  const auto first = cli_test::run(with(kShort, {"--gamma", "1.5,3", "--jobs", "2", "--out", out.string()}), dir.path());
  ASSERT_EQ(first.code, 0) << first.err;
  EXPECT_NE(first.out.find("2 points (2 computed, 0 reused)"), std::string::npos) << first.out;
  const std::string states = read_file(out / "states.csv");
  ASSERT_EQ(cli_test::count_lines(states), 3) << states;
  EXPECT_EQ(cli_test::lines_of(states)[0].substr(0, 50), "gamma,grains,frequency_hz,amplitude_m,layers,state");
  EXPECT_GT(cli_test::count_lines(read_file(out / "takeoff.csv")), 8);  // the inelastic ball takes off every period
  EXPECT_EQ(cli_test::temporary_files(out), 0);
  // The same plan again: nothing computed, the same table.
  const auto again = cli_test::run(with(kShort, {"--gamma", "1.5,3", "--out", out.string()}), dir.path());
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.out.find("(0 computed, 2 reused)"), std::string::npos) << again.out;
  EXPECT_EQ(read_file(out / "states.csv"), states);
  // A larger grid: only the new point computed, the old rows kept as they were.
  const auto more = cli_test::run(with(kShort, {"--gamma", "1.5:3:0.75", "--jobs", "1", "--out", out.string()}),
                                  dir.path());
  ASSERT_EQ(more.code, 0) << more.err;
  EXPECT_NE(more.out.find("3 points (1 computed, 2 reused)"), std::string::npos) << more.out;
  const std::vector<std::string> rows = cli_test::lines_of(read_file(out / "states.csv"));
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[1], cli_test::lines_of(states)[1]);
  EXPECT_EQ(rows[3], cli_test::lines_of(states)[2]);
  // A grid without the earlier points: they are kept, after its own.
  const auto apart = cli_test::run(with(kShort, {"--gamma", "2.5", "--out", out.string()}), dir.path());
  ASSERT_EQ(apart.code, 0) << apart.err;
  EXPECT_NE(apart.out.find("1 points (1 computed, 0 reused)"), std::string::npos) << apart.out;
  EXPECT_EQ(cli_test::count_lines(read_file(out / "states.csv")), 5);
  // The same points with one worker: the same rows (but the wall time).
  const auto serial = cli_test::run(with(kShort, {"--gamma", "1.5,3", "--jobs", "1", "--out", (dir / "one").string()}),
                                    dir.path());
  ASSERT_EQ(serial.code, 0) << serial.err;
  EXPECT_EQ(rows_without_wall_time(read_file(dir / "one" / "states.csv")), rows_without_wall_time(states));
  // Another frequency is another point of the axis: only its points computed.
  const auto axis = cli_test::run({"states", "--balls", "2", "--frequency", "41", "--ramp-periods", "2",
                                   "--transient-periods", "4", "--observe-periods", "8", "--no-figures", "--gamma",
                                   "1.5,3", "--out", out.string()},
                                  dir.path());
  ASSERT_EQ(axis.code, 0) << axis.err;
  EXPECT_NE(axis.out.find("2 points (2 computed, 0 reused)"), std::string::npos) << axis.out;
  EXPECT_EQ(cli_test::count_lines(read_file(out / "states.csv")), 7);
  // Another protocol into the folder: refused.
  const auto other = cli_test::run({"states", "--balls", "2", "--frequency", "40", "--ramp-periods", "3",
                                    "--transient-periods", "4", "--observe-periods", "8", "--no-figures", "--gamma",
                                    "1.5", "--out", out.string()},
                                   dir.path());
  EXPECT_EQ(other.code, 2);
  EXPECT_NE(other.err.find("holds the states of another scenario, drive or version"), std::string::npos) << other.err;
}

// The same scenario from another file (moved, or copied by a script) keeps the finished
// points, and so do other threads; an edited one is refused.
TEST(CliStates, TheSameScenarioFromAnotherFileKeepsThePoints) {
  ScratchDir dir;
  const auto printed = cli_test::run({"scenario"}, dir.path());
  ASSERT_EQ(printed.code, 0) << printed.err;
  fs::create_directories(dir / "moved");
  cli_test::write_file(dir / "a.toml", printed.out);
  std::string threads, edited;
  for (const std::string& line : cli_test::lines_of(printed.out)) {
    threads += (line.starts_with("threads = ") ? std::string("threads = 2") : line) + "\n";
    edited += (line.starts_with("friction = ") ? std::string("friction = 0.4") : line) + "\n";
  }
  cli_test::write_file(dir / "moved" / "a.toml", threads);
  cli_test::write_file(dir / "edited.toml", edited);
  const fs::path out = dir / "st";
  const auto first = cli_test::run(with(kShort, {(dir / "a.toml").string(), "--gamma", "1.5", "--out", out.string()}),
                                   dir.path());
  ASSERT_EQ(first.code, 0) << first.err;
  const auto moved = cli_test::run(
      with(kShort, {(dir / "moved" / "a.toml").string(), "--gamma", "1.5", "--out", out.string()}), dir.path());
  ASSERT_EQ(moved.code, 0) << moved.err;
  EXPECT_NE(moved.out.find("(0 computed, 1 reused)"), std::string::npos) << moved.out;
  const auto other = cli_test::run(
      with(kShort, {(dir / "edited.toml").string(), "--gamma", "1.5", "--out", out.string()}), dir.path());
  EXPECT_EQ(other.code, 2);
  EXPECT_NE(other.err.find("holds the states of another scenario"), std::string::npos) << other.err;
}

// A small bed: its take-offs (no grain on the floor), its packing profile per point.
TEST(CliStates, ABedGetsItsProfiles) {
  ScratchDir dir;
  const fs::path out = dir / "bed";
  const auto r = small_bed_states(dir, out, {"--gamma", "1.5,12", "--frequency", "25", "--no-figures"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto states = cli_test::lines_of(read_file(out / "states.csv"));
  ASSERT_EQ(states.size(), 3u);
  // The profile: bins of one diameter (1 cm) from the floor, packing fractions in (0, 1).
  const auto profile = cli_test::lines_of(read_file(out / "profiles.csv"));
  ASSERT_GT(profile.size(), 4u);
  std::string header = "gamma,grains,frequency_hz,height_m,packing_fraction";
  for (int k = 0; k < 8; ++k) header += ",packing_phase_" + std::to_string(k);
  EXPECT_EQ(profile[0], header);
  for (std::size_t k = 1; k < profile.size(); ++k) {
    const auto f = cli_test::split(profile[k], ',');
    ASSERT_EQ(f.size(), 13u);
    EXPECT_EQ(f[1], "30");
    EXPECT_GT(std::stod(f[4]), 0.0) << profile[k];
    EXPECT_LT(std::stod(f[4]), 0.91) << profile[k];  // below the densest packing of discs, pi / sqrt(12)
    // The time average is the phase bins' mean, weighted by their samples: 8 periods of 64
    // samples give each bin 64, give or take one at the window's ends, so the plain mean
    // differs by at most 8 bins x 0.91 x 1/512.
    double sum = 0;
    for (std::size_t b = 5; b < 13; ++b) {
      EXPECT_GE(std::stod(f[b]), 0.0) << profile[k];
      EXPECT_LT(std::stod(f[b]), 0.91) << profile[k];
      sum += std::stod(f[b]);
    }
    EXPECT_NEAR(std::stod(f[4]), sum / 8, 8 * 0.91 / 512) << profile[k];
  }
  // The depth: 30 discs of d = 1 cm on a floor of 5 cm, 6 layers.
  EXPECT_EQ(cli_test::split(states[1], ',')[4], "6") << states[1];
  EXPECT_NE(read_file(out / "takeoff.csv").find(",bed,"), std::string::npos);
  // The fields: the time average and 8 phase bins per point, well-formed ImageData whose
  // arrays have a value per node of the extent; the bed's mass is on the grid.
  for (const char* g : {"1.5", "12"}) {
    const std::string name = std::string("gamma_") + g + "_grains_30_f_25";
    const fs::path vti = out / "fields" / (name + ".vti");
    const std::string doc = read_file(vti);
    // Binary (appended raw, zlib) as the .vtp files: well-formed markup, the arrays decoded.
    const vtk_test::Vtp parts = vtk_test::split_vtp(doc);
    EXPECT_EQ(figure_test::xml_problem(parts.markup), "") << vti;
    EXPECT_EQ(parts.tail, "\n  </AppendedData>\n</VTKFile>\n") << vti;
    EXPECT_NE(parts.markup.find("compressor=\"vtkZLibDataCompressor\""), std::string::npos) << vti;
    const auto extent = cli_test::split(figure_test::attribute(doc, "WholeExtent"), ' ');
    ASSERT_EQ(extent.size(), 6u) << doc.substr(0, 400);
    const std::size_t nodes = (std::stoul(extent[1]) + 1) * (std::stoul(extent[3]) + 1);
    const std::vector<double> density = vtk_test::data_array(doc, "density");
    double mass = 0;
    for (double v : density) mass += v;
    EXPECT_EQ(density.size(), nodes);
    for (const char* name : {"solid_fraction", "temperature"})
      EXPECT_EQ(vtk_test::data_array(doc, name).size(), nodes) << name;
    EXPECT_EQ(vtk_test::data_array(doc, "velocity").size(), 3 * nodes);
    // Integrated density (per unit depth, h^2 per node) = the grains' mass: 30 discs of R = 5 mm.
    const double h = std::stod(cli_test::split(figure_test::attribute(doc, "Spacing"), ' ')[0]);
    const double m = 30 * 4.0 / 3.0 * std::numbers::pi * 1.25e-7 * 7700;
    EXPECT_NEAR(mass * h * h, m, 1e-6 * m);
    const std::string pvd = read_file(out / "fields" / (name + ".pvd"));
    EXPECT_EQ(figure_test::attribute_values(pvd, "file").size(), 8u) << pvd;
    for (const std::string& f : figure_test::attribute_values(pvd, "file")) EXPECT_TRUE(fs::exists(out / "fields" / f)) << f;
  }
  const std::string index = read_file(out / "index.html");
  for (const std::string& link : figure_test::local_links(index)) EXPECT_TRUE(fs::exists(out / link)) << link;
  EXPECT_NE(index.find("<th>deciding measure</th>"), std::string::npos);
  const auto balls = cli_test::run({"states", (dir / "bed.toml").string(), "--balls", "3", "--gamma", "2",
                                    "--frequency", "25", "--out", (dir / "x").string()},
                                   dir.path());
  EXPECT_EQ(balls.code, 2);
  EXPECT_NE(balls.err.find("--balls: only for a column"), std::string::npos) << balls.err;
}

// Two axes: Gamma and the column's grains; the tables key each point by (gamma, grains,
// frequency_hz), the figures draw the state diagram with the published thresholds.
TEST(CliStates, TwoAxesAndTheStateDiagram) {
  ScratchDir dir;
  const fs::path out = dir / "two";
  const auto r = cli_test::run({"states", "--balls", "1,2", "--gamma", "1.5,3", "--frequency", "40", "--ramp-periods",
                                "2", "--transient-periods", "4", "--observe-periods", "8", "--out", out.string()},
                               dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = cli_test::lines_of(read_file(out / "states.csv"));
  ASSERT_EQ(rows.size(), 5u);
  std::vector<std::string> points;
  for (std::size_t k = 1; k < rows.size(); ++k) {
    const auto f = cli_test::split(rows[k], ',');
    points.push_back(f[0] + "," + f[1] + "," + f[2] + "," + f[4]);  // gamma, grains, f, layers
  }
  EXPECT_EQ(points, (std::vector<std::string>{"1.5,1,40,1", "3,1,40,1", "1.5,2,40,2", "3,2,40,2"}));
  // Every row: as many fields as the header, and the measure that decided its state.
  const auto header = cli_test::split(rows[0], ',');
  const auto measure = static_cast<std::size_t>(std::find(header.begin(), header.end(), "verdict_measure") - header.begin());
  ASSERT_LT(measure, header.size());
  for (std::size_t k = 1; k < rows.size(); ++k) {
    EXPECT_EQ(cli_test::split(rows[k], ',').size(), header.size()) << rows[k];
    EXPECT_FALSE(cli_test::split(rows[k], ',')[measure].empty()) << rows[k];
  }
  for (const std::string& line : cli_test::lines_of(read_file(out / "takeoff.csv"))) {
    if (line.find(",column,") == std::string::npos) continue;
    EXPECT_TRUE(line.find(",1,40,") != std::string::npos || line.find(",2,40,") != std::string::npos) << line;
  }
  // The published thresholds: every row has the header's fields (no comma inside one).
  const auto published = cli_test::lines_of(read_file(out / "published_boundaries.csv"));
  ASSERT_GE(published.size(), 3u);
  const std::size_t fields = cli_test::split(published[0], ',').size();
  for (const std::string& line : published) EXPECT_EQ(cli_test::split(line, ',').size(), fields) << line;
  EXPECT_NE(read_file(out / "published_boundaries.csv").find(",2.5,about,"), std::string::npos);
  for (const char* name : {"states_diagram", "states_bifurcation", "states_spectrum"}) {
    EXPECT_GT(figure_test::png_info(out / (std::string(name) + ".png")).width, 0) << name << "\n" << r.out << r.err;
    EXPECT_EQ(figure_test::xml_problem(read_file(out / (std::string(name) + ".svg"))), "") << name;
  }
  const std::string index = read_file(out / "index.html");
  for (const std::string& link : figure_test::local_links(index)) EXPECT_TRUE(fs::exists(out / link)) << link;
  EXPECT_NE(index.find("states_diagram.svg"), std::string::npos);
  expect_diagram_fits_the_grid(out, "layers");
  // Each verdict in words: one item per point.
  EXPECT_NE(index.find("<h2>Verdicts</h2>"), std::string::npos);
  EXPECT_NE(index.find("<li>Gamma = 3, N = 2, f = 40 Hz: "), std::string::npos) << index;
}

// A small bed (30 discs on 5 cm: 6 layers) over Gamma 2 and 3 at 20 Hz: its diagram
// fits the grid (one depth: its axis spanned 3 to 13.5 layers), the report tabulates
// each point's verdict with its measure, and `plot DIR` draws the figures and the
// report again from the tables, the same bytes.
TEST(CliStates, ABedsFolderIsRedrawnByPlot) {
  ScratchDir dir;
  const fs::path out = dir / "bed";
  const auto r = small_bed_states(dir, out, {"--gamma", "2:3:1", "--frequency", "20"});
  ASSERT_EQ(r.code, 0) << r.err;
  expect_diagram_fits_the_grid(out, "layers");
  EXPECT_EQ(extent_of(out / "states.csv", "layers"), std::make_pair(6.0, 6.0));

  // The report: one row per point of its parameters, state and deciding measure (value,
  // noise, threshold), not the table's 44 columns, which states.csv keeps (linked).
  const std::string index = read_file(out / "index.html");
  const auto rows = cli_test::lines_of(read_file(out / "states.csv"));
  ASSERT_EQ(rows.size(), 3u);
  const std::size_t at = index.find("<table>");
  ASSERT_NE(at, std::string::npos) << index;
  const std::string table = index.substr(at, index.find("</table>", at) - at);
  std::vector<std::string> trs;
  for (std::size_t k = table.find("<tr>"); k != std::string::npos; k = table.find("<tr>", k + 1))
    trs.push_back(table.substr(k, table.find("</tr>", k) - k));
  ASSERT_EQ(trs.size(), rows.size()) << table;
  EXPECT_NE(trs[0].find("<th>state</th><th>deciding measure</th><th>value</th><th>noise</th><th>threshold</th>"),
            std::string::npos)
      << trs[0];
  const auto header = cli_test::split(rows[0], ',');
  const auto measure = static_cast<std::size_t>(std::find(header.begin(), header.end(), "verdict_measure") - header.begin());
  for (std::size_t k = 0; k < trs.size(); ++k) {
    std::size_t cells = 0;
    for (const char* tag : {"<td", "<th"})
      for (std::size_t c = trs[k].find(tag); c != std::string::npos; c = trs[k].find(tag, c + 1)) ++cells;
    EXPECT_EQ(cells, 11u) << trs[k];  // Gamma, N, f, A, depth, state, measure, value, noise, threshold, ball
    if (k == 0) continue;
    const auto f = cli_test::split(rows[k], ',');
    EXPECT_EQ(trs[k].rfind("<tr><td>" + f[0] + "</td><td>" + f[1] + "</td><td>20</td>", 0), 0u) << trs[k];
    EXPECT_NE(trs[k].find("<code>" + f.at(measure) + "</code>"), std::string::npos) << trs[k];
  }
  EXPECT_EQ(index.find("<th>roll_speed_m_s</th>"), std::string::npos);
  EXPECT_NE(index.find("<a href=\"states.csv\">states.csv</a>"), std::string::npos);
  for (const std::string& link : figure_test::local_links(index)) EXPECT_TRUE(fs::exists(out / link)) << link;

  // Redrawn without simulating: every figure whole, the same as states drew.
  std::map<std::string, std::string> drawn;
  for (const char* name : {"states_diagram", "states_bifurcation", "states_spectrum", "states_profiles"})
    for (const char* ext : {".png", ".svg"}) drawn[std::string(name) + ext] = read_file(out / (std::string(name) + ext));
  drawn["index.html"] = index;
  for (const auto& [name, bytes] : drawn) fs::remove(out / name);
  const auto p = cli_test::run({"plot", out.string()}, dir.path());
  ASSERT_EQ(p.code, 0) << p.err;
  EXPECT_NE(p.out.find("report "), std::string::npos) << p.out;
  for (const auto& [name, bytes] : drawn) {
    if (name.ends_with(".png")) {
      EXPECT_TRUE(figure_test::png_info(out / name).valid) << name;
      EXPECT_NE(p.out.find(name), std::string::npos) << name << " not named: " << p.out;
    } else {
      EXPECT_EQ(read_file(out / name), bytes) << name;
    }
  }
  EXPECT_EQ(figure_test::xml_problem(read_file(out / "states_diagram.svg")), "");
  EXPECT_EQ(cli_test::temporary_files(out), 0);

  // A 3D bed's surface pattern (docs/model.md section 18.7), here written into the
  // table by hand: said in words and given its column; the 2D bed above had none.
  {
    auto lines = cli_test::lines_of(read_file(out / "states.csv"));
    auto f = cli_test::split(lines[1], ',');
    const auto col = [&](const char* name) {
      return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
    };
    f.at(col("pattern")) = "stripes";
    f.at(col("pattern_period_drive_periods")) = "2";
    f.at(col("pattern_wavelength_m")) = "0.0101";
    f.at(col("pattern_coherence")) = "0.8";
    f.at(col("pattern_coherence_threshold")) = "0.5";
    f.at(col("pattern_order_2")) = "0.93";
    std::string row;
    for (const auto& c : f) row += (row.empty() ? "" : ",") + c;
    std::string text = lines[0] + "\n" + row + "\n";
    for (std::size_t k = 2; k < lines.size(); ++k) text += lines[k] + "\n";
    cli_test::write_file(out / "states.csv", text);
    const auto again = cli_test::run({"plot", out.string()}, dir.path());
    ASSERT_EQ(again.code, 0) << again.err;
    const std::string html = read_file(out / "index.html");
    EXPECT_NE(html.find("its surface pattern is stripes at f/2: wavelength 10.1 mm, coherence 0.8"), std::string::npos)
        << html;
    EXPECT_NE(html.find("<th>surface pattern</th>"), std::string::npos);
    EXPECT_NE(html.find("<td class=\"l\">stripes f/2, 10.1 mm</td>"), std::string::npos);
  }

  // Measured onsets belong to a column's onset figures; a plan not of states is refused.
  const auto e = cli_test::run({"plot", out.string(), "--experiment", (dir / "bed.toml").string()}, dir.path());
  EXPECT_EQ(e.code, 2);
  EXPECT_NE(e.err.find("holds a states grid"), std::string::npos) << e.err;
  cli_test::write_file(out / "states_plan.txt", "something else\n");
  const auto bad = cli_test::run({"plot", out.string()}, dir.path());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("states_plan.txt is not one of `shakedem states`"), std::string::npos) << bad.err;
}

// A point whose simulation stops (a spring so soft that the column's impacts at
// Gamma = 8 overlap past 0.1 R; at 1.5 it holds) is named, the others are computed and
// kept, the command exits 3, and a rerun computes only the failed point.
TEST(CliStates, AFailingPointIsNamedAndTheOthersKept) {
  ScratchDir dir;
  cli_test::write_file(dir / "soft.toml", "[contact]\nnormal = \"linear_dashpot\"\nrestitution = 0.9\nstiffness_n_m = 4000\n");
  const fs::path out = dir / "st";
  const auto states = [&](const std::string& gamma, const fs::path& to, bool figures) {
    std::vector<std::string> a{"states", (dir / "soft.toml").string(), "--balls", "2", "--frequency", "40",
                               "--ramp-periods", "2", "--transient-periods", "4", "--observe-periods", "8",
                               "--gamma", gamma, "--jobs", "1", "--out", to.string()};
    if (!figures) a.push_back("--no-figures");
    return a;
  };
  const auto args = states("1.5,8", out, false);
  const auto first = cli_test::run(args, dir.path());
  EXPECT_EQ(first.code, 3) << first.err;
  EXPECT_NE(first.err.find("1 of 2 points failed"), std::string::npos) << first.err;
  EXPECT_NE(first.err.find("the point Gamma = 8, N = 2 (f = 40 Hz, A = 1.242 mm): runaway overlap"), std::string::npos)
      << first.err;
  EXPECT_NE(first.out.find("2 points (1 computed, 0 reused, 1 failed)"), std::string::npos) << first.out;
  const std::vector<std::string> rows = cli_test::lines_of(read_file(out / "states.csv"));
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].substr(0, 4), "1.5,");
  const auto again = cli_test::run(args, dir.path());
  EXPECT_EQ(again.code, 3) << again.err;
  EXPECT_NE(again.out.find("2 points (0 computed, 1 reused, 1 failed)"), std::string::npos) << again.out;
  EXPECT_EQ(cli_test::count_lines(read_file(out / "states.csv")), 2);
  // Every point failing, with figures asked for: still the failures' message and exit 3.
  const auto all = cli_test::run(states("8", dir / "none", true), dir.path());
  EXPECT_EQ(all.code, 3) << all.err;
  EXPECT_NE(all.err.find("1 of 1 points failed"), std::string::npos) << all.err;
}

TEST(CliStates, BadInputExitsWithCodeTwo) {
  ScratchDir dir;
  const auto out = (dir / "bad").string();
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"--gamma", "3:1:0.5", "--out", out}, "--gamma = 3:1:0.5: needs START <= STOP and STEP > 0"},
      {{"--gamma", "1,x", "--out", out}, "--gamma = 1,x: \"x\" is not a number"},
      {{"--gamma", "0,2", "--out", out}, "--gamma = 0: each must be a number in (0, 1000]"},
      {{"--gamma", "1:1e9:1", "--out", out}, "points; at most 10000 allowed"},
      {{"--gamma", "2,2.0", "--out", out}, "--gamma = 2,2.0: 2 is given twice"},
      {{"--gamma", "2", "--amplitude", "1e-3", "--out", out}, "--frequency or --amplitude: give exactly one"},
  };
  for (const auto& [args, message] : cases) {
    const auto r = cli_test::run(with(kShort, args), dir.path());
    EXPECT_EQ(r.code, 2) << message;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  }
  const std::vector<std::pair<std::vector<std::string>, std::string>> axes{
      {{"--balls", "2.5", "--frequency", "40"}, "--balls = 2.5: each must be an integer in (0, 100000]"},
      {{"--grains", "20", "--frequency", "40"}, "--grains: only for a bed"},
      {{"--frequency", "-1"}, "--frequency = -1 Hz: each must be a number in (0, 1e+06]"},
      {{"--amplitude", "1e-3,1e-3"}, "--amplitude = 1e-3,1e-3: 0.001 is given twice"},
  };
  for (const auto& [args, message] : axes) {
    const auto r = cli_test::run(with({"states", "--gamma", "2", "--out", out}, args), dir.path());
    EXPECT_EQ(r.code, 2) << message;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  }
  const auto six = cli_test::run({"states", "--gamma", "2", "--frequency", "30", "--observe-periods", "6", "--out", out},
                                 dir.path());
  EXPECT_EQ(six.code, 2);
  EXPECT_NE(six.err.find("--observe-periods = 6 drive periods: must be a multiple of 4"), std::string::npos) << six.err;
  const auto collision = cli_test::run({"states", std::string(SHAKEDEM_SOURCE_DIR) + "/examples/collision.toml",
                                        "--gamma", "2", "--frequency", "30", "--out", out},
                                       dir.path());
  EXPECT_EQ(collision.code, 2);
  EXPECT_NE(collision.err.find("holds a collision, which has no states"), std::string::npos) << collision.err;
}

}  // namespace
