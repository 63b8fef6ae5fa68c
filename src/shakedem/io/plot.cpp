#include "shakedem/io/plot.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <utility>
#include <system_error>

#include <fmt/format.h>

#include "shakedem/base/atomic_file.hpp"
#include "shakedem/io/frames_csv.hpp"
#include "shakedem/io/gnuplot.hpp"

namespace shakedem {

namespace {

std::string arg(double v) { return std::isfinite(v) ? fmt::format("{:.17g}", v) : ""; }

// A whole figure: a PNG ending with its IEND chunk, an SVG with its closing tag.
// gnuplot exits 0 when its output could not be written (a full disk leaves an
// empty or cut file): such a file is not published.
bool complete_figure(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return false;
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (file.extension() == ".png")
    return text.size() >= 20 && text.starts_with("\x89PNG") && text.ends_with(std::string("IEND\xae\x42\x60\x82"));
  const std::size_t end = text.rfind("</svg>");
  return end != std::string::npos && text.find_first_not_of(" \t\r\n", end + 6) == std::string::npos;
}

// Copies the script and plots/style.gp to DIR/plots/, runs it in DIR with its outputs going to
// a private folder DIR/.figures.XXXXXX/ (mkdtemp: new, this user's alone, so
// nothing planted there is written through), and renames each NAME.{png,svg}
// into DIR once gnuplot has written them all; the private folder is removed.
// `into`: a folder inside DIR (made already) that the figures go to instead.
void draw(const std::filesystem::path& dir, const std::string& script, const std::vector<std::string>& args,
          const std::vector<std::string>& outputs, const std::filesystem::path& into = {}) {
  namespace fs = std::filesystem;
  make_subfolder(dir, "plots", "--out");
  write_file_atomically(dir / "plots" / script, plot_script(script));
  write_file_atomically(dir / "plots" / "style.gp", plot_script("style.gp"));  // the style every script loads
  const PrivateFolder tmp(dir, ".figures");
  run_gnuplot(dir, fmt::format("tmp_prefix='{}/'", tmp.name()), fs::path("plots") / script, args);
  for (const std::string& name : outputs)
    for (const char* ext : {".png", ".svg"}) {
      const fs::path made = tmp.path() / (name + ext);
      std::error_code ec;
      if (!fs::is_regular_file(fs::symlink_status(made, ec)) || !complete_figure(made))
        throw ToolError(
            fmt::format("gnuplot did not write {} whole (plots/{})", (dir / into / (name + ext)).string(), script));
    }
  for (const std::string& name : outputs)
    for (const char* ext : {".png", ".svg"}) publish_file(tmp.path() / (name + ext), dir / into / (name + ext));
}

template <class T>
void add_unique(std::vector<T>& v, const T& x) {
  if (std::find(v.begin(), v.end(), x) == v.end()) v.push_back(x);
}

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const std::string& s : v) out += (out.empty() ? "" : " ") + s;
  return out;
}

// The rows of published_boundaries.csv after its header and their first fields,
// joined by the byte 0x1f (states_diagram.gp's ARG3 and ARG4; what its awk did).
std::pair<int, std::string> published_labels(const std::filesystem::path& csv) {
  std::ifstream in(csv, std::ios::binary);
  std::string line, labels;
  int rows = 0;
  if (!in || !std::getline(in, line)) return {0, ""};
  while (std::getline(in, line)) {
    std::string label = line.substr(0, line.find(','));
    std::erase_if(label, [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; });
    labels += (rows++ ? "\x1f" : "") + label;
  }
  return {rows, labels};
}

}  // namespace

std::vector<Figure> draw_onset_figures(const std::filesystem::path& dir, const std::vector<OnsetRow>& rows, double g,
                                       const ExperimentData* experiment, double fmin_hz, double fmax_hz) {
  std::vector<int> balls;
  std::vector<std::string> protocols;
  for (const OnsetRow& row : rows)
    if (row.result.detached) add_unique(balls, row.result.balls);
  std::sort(balls.begin(), balls.end());
  for (const char* p : {"ramp", "paper", "wiggle", "chirp"})
    for (const OnsetRow& row : rows)
      if (row.result.detached && keyword(row.result.protocol) == p) add_unique(protocols, std::string(p));
  if (balls.empty()) return {};
  std::vector<int> measured;
  if (experiment)
    for (const ExperimentPoint& p : experiment->points) add_unique(measured, p.balls);
  std::sort(measured.begin(), measured.end());
  std::vector<std::string> b, m;
  for (int n : balls) b.push_back(std::to_string(n));
  for (int n : measured) m.push_back(std::to_string(n));
  draw(dir, "onset.gp", {join(b), join(protocols), arg(g), join(m), arg(fmin_hz), arg(fmax_hz)},
       {"onset_acceleration", "onset_gamma"});
  return {{"onset_acceleration", "Critical acceleration A ω_c² vs critical frequency f_c (the paper's Fig. 8)"},
          {"onset_gamma", "Γ_c = A ω_c² / g vs critical frequency f_c, with the line Γ = 1 (the paper's Fig. 9)"}};
}

std::vector<Figure> draw_run_figures(const std::filesystem::path& dir, const RunSummary& run, const Scenario& sc) {
  std::vector<Figure> figures;
  draw(dir, "run.gp",
       {std::to_string(run.balls - 1), run.separation.detached ? arg(run.separation.time_s) : "", arg(run.amplitude_m),
        arg(run.frequency_hz), run.protocol, arg(run.gamma)},
       {"run_heights"});
  figures.push_back({"run_heights", "Plate and the top two grains vs time, and the gap between the top two grains"});
  if (std::filesystem::exists(dir / "frames.csv")) {
    const auto frames = read_frames_csv(dir / "frames.csv");
    if (!frames.empty()) {
      const ColumnSpec& c = sc.model.column;
      draw(dir, "snapshots.gp",
           {std::to_string(frames.size()), arg(c.tube ? c.radius_m + c.tube_clearance_m : 0.0), arg(c.radius_m)},
           {"snapshots"});
      figures.push_back({"snapshots", "Snapshots of the column (the paper's Fig. 7)"});
    }
  }
  return figures;
}

std::vector<Figure> draw_bed_figures(const std::filesystem::path& dir, int grains, double amplitude_m,
                                     double frequency_hz, double gamma) {
  draw(dir, "bed.gp", {std::to_string(grains), arg(amplitude_m), arg(frequency_hz), arg(gamma)}, {"bed_periods"});
  return {{"bed_periods",
           "The bed per drive period: expansion, the top layer's airborne fraction, granular temperature, contacts"}};
}

namespace {
std::vector<std::string> bed_picture_args(const BedPictureLabels& b) {
  return {std::to_string(b.dimension), std::to_string(b.grains), arg(b.amplitude_m), arg(b.frequency_hz),
          arg(b.gamma),  arg(b.width_m), b.cylinder ? "cylinder" : "box"};
}
}  // namespace

std::vector<Figure> draw_bed_snapshot_figures(const std::filesystem::path& dir, const BedPictureLabels& b) {
  draw(dir, "bed_snapshots.gp", bed_picture_args(b), {"bed_snapshots"});
  return {{"bed_snapshots", b.dimension == 3 ? "The grains at phases of the last drive period: side view (x-z, "
                                               "coloured by speed) and top view (x-y, coloured by height)"
                                             : "The grains at phases of the last drive period, coloured by speed"}};
}

void draw_bed_movie(const std::filesystem::path& dir, const BedPictureLabels& b) {
  namespace fs = std::filesystem;
  const std::string script = "bed_movie.gp";
  make_subfolder(dir, "plots", "--out");
  write_file_atomically(dir / "plots" / script, plot_script(script));
  const PrivateFolder tmp(dir, ".figures");
  run_gnuplot(dir, fmt::format("tmp_prefix='{}/'", tmp.name()), fs::path("plots") / script, bed_picture_args(b));
  const fs::path made = tmp.path() / "bed_movie.gif";
  std::error_code ec;
  std::string gif;
  if (fs::is_regular_file(fs::symlink_status(made, ec))) {
    std::ifstream in(made, std::ios::binary);
    gif.assign((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  if (!(gif.size() > 13 && gif.starts_with("GIF89a") && gif.back() == '\x3b'))
    throw ToolError(fmt::format("gnuplot did not write {} whole (plots/{})", (dir / "bed_movie.gif").string(), script));
  publish_file(made, dir / "bed_movie.gif");
}

std::vector<Figure> draw_bed_onset_figures(const std::filesystem::path& dir, int grains, int dimension,
                                           double amplitude_m, double threshold, double gamma_c, double gamma_low) {
  draw(dir, "bed_onset.gp",
       {std::to_string(grains), std::to_string(dimension), arg(amplitude_m), arg(threshold), arg(gamma_c),
        arg(gamma_low)},
       {"bed_onset"});
  return {{"bed_onset",
           "Surface fluidization: the top layer's largest airborne fraction vs Γ, against a rigid inelastic body"}};
}

std::vector<Figure> draw_collision_figures(const std::filesystem::path& dir, const Scenario& s) {
  const ContactSpec& c = s.model.sim.contact;
  const bool theory = c.normal == HertzBrilliantov::keyword;
  draw(dir, "collision.gp",
       {c.normal, arg(s.collision.radius_m), theory ? arg(c.dissipation_s) : "",
        c.clamp_attractive ? "clamped" : "unclamped", theory ? "1" : "0"},
       {"collision_restitution"});
  return {{"collision_restitution",
           theory ? "Restitution ε vs impact speed v: the simulated collisions and the viscoelastic theory "
                   "(Schwager and Pöschel 1998)"
                  : "Restitution ε vs impact speed v: the simulated collisions"}};
}

std::vector<Figure> draw_states_figures(const std::filesystem::path& dir, const std::string& grains, bool bed,
                                        const std::string& fixed, const std::string& y_column) {
  std::string ns = grains;  // "2, 20" -> "2 20": gnuplot's words
  ns.erase(std::remove(ns.begin(), ns.end(), ','), ns.end());
  const std::string system = fmt::format("{} of N = {}", bed ? "bed" : "column", grains);
  draw(dir, "states.gp", {ns, fixed, bed ? "bed" : "column"}, {"states_bifurcation"});
  const auto [count, labels] = published_labels(dir / "published_boundaries.csv");
  draw(dir, "states_diagram.gp", {y_column, system + ", " + fixed, std::to_string(count), labels}, {"states_diagram"});
  draw(dir, "states_spectrum.gp", {ns, system + ", " + fixed}, {"states_spectrum"});
  std::vector<Figure> out{
      {"states_diagram", fmt::format("State diagram of the {}, with the published thresholds", system)},
      {"states_bifurcation",
       fmt::format("Take-off phase per drive period against Γ: the {} and the inelastic ball", bed ? "bed" : "column")},
      {"states_spectrum", "The centre of mass's response at f/2 and f/4 against Γ, beside the inelastic ball's period"}};
  if (bed) {
    draw(dir, "states_profiles.gp", {ns, fixed}, {"states_profiles"});
    out.push_back({"states_profiles", "Packing fraction against height, time-averaged, per point"});
  }
  return out;
}

Figure draw_states_pattern_figure(const std::filesystem::path& dir, const std::string& point, const PatternLabels& l) {
  draw(dir, "states_pattern.gp", {point, l.point, l.pattern, std::to_string(l.period), arg(l.wavelength_m), arg(l.ring)},
       {"states_pattern"}, point);
  return {point + "/states_pattern",
          fmt::format("{}: the surface's top view and the power spectrum its pattern verdict judged", l.point)};
}

}  // namespace shakedem
