#include "shakedem/io/collision_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace shakedem {

namespace {
// 17 significant digits (the double again when read back); empty for NaN.
std::string field(double v) { return std::isfinite(v) ? fmt::format("{:.17g}", v) : ""; }
}  // namespace

std::string collision_csv(const std::vector<CollisionPoint>& points) {
  std::string out = std::string(kCollisionCsvHeader) + "\n";
  for (const CollisionPoint& p : points)
    out += fmt::format("{},{},{},{},{},{},{},{}\n", field(p.speed_m_s), field(p.sim.restitution),
                       field(p.theory.restitution), field(p.sim.contact_time_s), field(p.theory.contact_time),
                       field(p.sim.max_overlap_m), field(p.sim.dt_s), p.sim.steps);
  return out;
}

std::string collision_theory_csv(const Scenario& s, int count) {
  std::string out = "speed_m_s,restitution_theory,contact_time_theory_s\n";
  const std::vector<double> speeds = s.collision.speeds();
  const auto [lo, hi] = std::minmax_element(speeds.begin(), speeds.end());
  const double a = std::log(*lo / 3.0), b = std::log(*hi * 3.0);
  for (int i = 0; i < count; ++i) {
    const double v = std::exp(a + (b - a) * i / (count - 1));
    const CollisionPoint p = collision_theory(collision_spec(s, v));
    if (!p.has_theory) continue;
    out += fmt::format("{},{},{}\n", field(v), field(p.theory.restitution), field(p.theory.contact_time));
  }
  return out;
}

json::Object collision_json(const CollisionSpec& spec, const CollisionPoint& p) {
  json::Object o;
  o.num("restitution", p.sim.restitution)
      .num("contact_time_s", p.sim.contact_time_s)
      .num("max_overlap_m", p.sim.max_overlap_m)
      .num("speed_m_s", p.speed_m_s)
      .num("dt_s", p.sim.dt_s)
      .str("normal", spec.contact.normal)
      .boolean("clamp_attractive", spec.contact.clamp_attractive);
  if (p.has_theory)
    o.num("damping_parameter_a", p.damping_parameter_a)
        .num("theory_restitution", p.theory.restitution)
        .num("theory_contact_time_s", p.theory.contact_time)
        .num("theory_max_overlap_m", p.theory.max_overlap);
  return o;
}

}  // namespace shakedem
