// A collision experiment's tables and JSON: collision.csv (one row per impact
// speed, the simulation beside its theory), collision_theory.csv (the theory's
// restitution over a range of speeds, the figure's curve) and the JSON object
// of one collision (`collide --json`).
//
//   collision.csv: speed_m_s, restitution, restitution_theory, contact_time_s,
//     contact_time_theory_s, max_overlap_m, dt_s, steps (a theory column is
//     empty where the normal law has no theory)
//   collision_theory.csv: speed_m_s, restitution_theory, contact_time_theory_s
#pragma once

#include <string>
#include <vector>

#include "shakedem/experiment/scenario.hpp"
#include "shakedem/io/json.hpp"

namespace shakedem {

inline constexpr const char* kCollisionCsvHeader =
    "speed_m_s,restitution,restitution_theory,contact_time_s,contact_time_theory_s,max_overlap_m,dt_s,steps";

std::string collision_csv(const std::vector<CollisionPoint>& points);

// The theory at `count` speeds spaced evenly in log v over [v_min / 3, 3 v_max]
// of the scenario's speeds; only the header for a law without a theory.
std::string collision_theory_csv(const Scenario& s, int count = 100);

// One collision as `collide --json` prints it: restitution, contact_time_s,
// max_overlap_m, speed_m_s, dt_s, normal, clamp_attractive and, with a theory,
// damping_parameter_a and theory_restitution, theory_contact_time_s, theory_max_overlap_m.
json::Object collision_json(const CollisionSpec& spec, const CollisionPoint& p);

}  // namespace shakedem
