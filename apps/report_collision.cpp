// A collision experiment's folder as a report: DIR/index.html and `shakedem
// plot DIR` for a collision folder (its figure again from its tables and
// scenario.toml, without simulating).
#include "report_collision.hpp"

#include <fmt/format.h>

#include "report_bed.hpp"
#include "shakedem/base/atomic_file.hpp"
#include "shakedem/base/error.hpp"
#include "shakedem/io/collision_table.hpp"

namespace shakedem::cli {

namespace fs = std::filesystem;

std::string collision_title(const Scenario& s) {
  const std::size_t n = s.collision.speeds().size();
  return fmt::format("Head-on collision of two grains: R = {:g} m, {} ({}), {} impact speed{}", s.collision.radius_m,
                     s.model.sim.contact.normal, s.model.sim.contact.clamp_attractive ? "clamped" : "unclamped", n,
                     n == 1 ? "" : "s");
}

void write_collision_index(const fs::path& dir, const Scenario& s, const std::vector<Figure>& figures) {
  write_folder_index(
      dir, collision_title(s), figures,
      fs::exists(dir / "collision_theory.csv") ? "collision.csv, collision_theory.csv" : "collision.csv");
}

bool is_collision_folder(const fs::path& dir) {
  return fs::exists(dir / "scenario.toml") && fs::exists(dir / "collision.csv");
}

std::vector<Figure> plot_collision_folder(const fs::path& dir) {
  Scenario s = load_scenario(dir / "scenario.toml");
  finalize(s);
  if (!s.is_collision())
    throw ParameterError(
        fmt::format("DIR = {}: its scenario.toml holds a {}, not a collision", dir.string(), s.experiment));
  if (s.model.sim.contact.normal == HertzBrilliantov::keyword && !fs::exists(dir / "collision_theory.csv"))
    write_file_atomically(dir / "collision_theory.csv", collision_theory_csv(s));
  const std::vector<Figure> figures = draw_collision_figures(dir, s);
  write_collision_index(dir, s, figures);
  return figures;
}

}  // namespace shakedem::cli
