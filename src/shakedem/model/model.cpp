#include "shakedem/model/model.hpp"

#include <array>

namespace shakedem {
namespace {

template <class Law>
struct Row {
  std::string_view keyword;
  std::string_view description;
  Law (*make)(const ContactSpec&);
};

const std::array<Row<NormalLaw>, 2> kNormalLaws{{
    {HertzBrilliantov::keyword, "viscoelastic Hertz, Brilliantov et al. 1996 (A_d in s)",
     [](const ContactSpec& s) -> NormalLaw {
       HertzBrilliantov law{s.dissipation_s, s.clamp_attractive};
       law.validate();
       return law;
     }},
    {LinearDashpot::keyword, "linear spring-dashpot, constant restitution",
     [](const ContactSpec& s) -> NormalLaw {
       LinearDashpot law;
       law.stiffness_n_m = s.stiffness_n_m;
       law.restitution = s.restitution;
       law.clamp_attractive = s.clamp_attractive;
       law.validate();
       return law;
     }},
}};

const std::array<Row<TangentialLaw>, 3> kTangentialLaws{{
    {HaffWerner::keyword, "viscous friction capped by Coulomb, Haff & Werner 1986",
     [](const ContactSpec& s) -> TangentialLaw {
       HaffWerner law{s.tangential_damping_kg_s, s.friction};
       law.validate();
       return law;
     }},
    {CundallStrack::keyword, "tangential spring and dashpot capped by Coulomb (static friction), Cundall & Strack 1979",
     [](const ContactSpec& s) -> TangentialLaw {
       CundallStrack law{s.tangential_stiffness_ratio, s.tangential_damping_kg_s, s.friction};
       law.validate();
       return law;
     }},
    {Frictionless::keyword, "no tangential force",
     [](const ContactSpec&) -> TangentialLaw { return Frictionless{}; }},
}};

template <class Table>
std::string keywords(const Table& table) {
  std::string out;
  for (const auto& row : table) {
    if (!out.empty()) out += ", ";
    out += row.keyword;
  }
  return out;
}

template <class Table>
auto make_from(const Table& table, std::string_view key, std::string_view keyword, const ContactSpec& spec) {
  for (const auto& row : table)
    if (row.keyword == keyword) return row.make(spec);
  keyword_fail(key, keyword, "must be one of " + keywords(table));
}

}  // namespace

NormalLaw make_normal_law(const ContactSpec& spec) {
  return make_from(kNormalLaws, "contact.normal", spec.normal, spec);
}
TangentialLaw make_tangential_law(const ContactSpec& spec) {
  return make_from(kTangentialLaws, "contact.tangential", spec.tangential, spec);
}
std::string normal_law_keywords() { return keywords(kNormalLaws); }
std::string tangential_law_keywords() { return keywords(kTangentialLaws); }

}  // namespace shakedem
