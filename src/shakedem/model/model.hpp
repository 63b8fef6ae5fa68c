// The contact model: a normal law and a tangential law, each chosen by keyword
// from one table (the LAMMPS GRANULAR pattern: one row per sub-model).
//
// The choice is resolved once into a std::variant; the force loop is compiled
// for each combination (engine/simulation.hpp visits the variants once per force
// evaluation), so there is no virtual call or keyword dispatch per contact.
#pragma once

#include <initializer_list>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "shakedem/model/contact_spec.hpp"
#include "shakedem/model/normal_force.hpp"
#include "shakedem/model/tangential_force.hpp"

namespace shakedem {

using NormalLaw = std::variant<HertzBrilliantov, LinearDashpot>;
using TangentialLaw = std::variant<HaffWerner, CundallStrack, Frictionless>;


// Validated construction; unknown keywords list the valid ones.
NormalLaw make_normal_law(const ContactSpec& spec);
TangentialLaw make_tangential_law(const ContactSpec& spec);

// The parameters the laws of `spec` read (normal law first), then those of
// the laws named in `also` that are new; and the union of every registered
// law's. Each key once, in registry order.
std::vector<LawParam> law_params(const ContactSpec& spec, std::initializer_list<std::string_view> also = {});
const std::vector<LawParam>& all_law_params();

// "hertz_brilliantov, linear_dashpot" etc., for help texts and messages.
std::string normal_law_keywords();

inline std::string_view keyword_of(const NormalLaw& law) {
  return std::visit([](const auto& l) -> std::string_view { return l.keyword; }, law);
}
inline std::string_view keyword_of(const TangentialLaw& law) {
  return std::visit([](const auto& l) -> std::string_view { return l.keyword; }, law);
}

}  // namespace shakedem
