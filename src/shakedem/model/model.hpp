// The contact model: a normal law and a tangential law, each chosen by keyword
// from one table (the LAMMPS GRANULAR pattern: one row per sub-model).
//
// The choice is resolved once into a std::variant; the force loop is compiled
// for each combination (engine/simulation.hpp visits the variants once per force
// evaluation), so there is no virtual call or keyword dispatch per contact.
#pragma once

#include <string>
#include <string_view>
#include <variant>

#include "shakedem/model/normal_force.hpp"
#include "shakedem/model/tangential_force.hpp"

namespace shakedem {

using NormalLaw = std::variant<HertzBrilliantov, LinearDashpot>;
using TangentialLaw = std::variant<HaffWerner, CundallStrack, Frictionless>;

// Plain description of a contact model, as read from a scenario or options.
// Each law reads only the fields it needs.
struct ContactSpec {
  std::string normal = "hertz_brilliantov";
  std::string tangential = "haff_werner";
  double dissipation_s = 3e-6;      // hertz_brilliantov: A_d [s]
  bool clamp_attractive = true;     // both normal laws: F_n = max(F_n, 0)
  double stiffness_n_m = 1e7;       // linear_dashpot: k [N/m]
  double restitution = 0.9;         // linear_dashpot: e [-]
  double tangential_damping_kg_s = 0.3;  // haff_werner, cundall_strack: gamma_t [kg/s]
  double friction = 0.5;            // haff_werner, cundall_strack: mu [-]
  double tangential_stiffness_ratio = 2.0 / 7.0;  // cundall_strack: kappa = k_t / k_n [-]
};

// Validated construction; unknown keywords list the valid ones.
NormalLaw make_normal_law(const ContactSpec& spec);
TangentialLaw make_tangential_law(const ContactSpec& spec);

// "hertz_brilliantov, linear_dashpot" etc., for help texts and messages.
std::string normal_law_keywords();
std::string tangential_law_keywords();

inline std::string_view keyword_of(const NormalLaw& law) {
  return std::visit([](const auto& l) -> std::string_view { return l.keyword; }, law);
}
inline std::string_view keyword_of(const TangentialLaw& law) {
  return std::visit([](const auto& l) -> std::string_view { return l.keyword; }, law);
}

}  // namespace shakedem
