#include "shakedem/model/model.hpp"

#include <array>
#include <span>
#include <string>

namespace shakedem {
namespace {

template <class Law>
struct Row {
  std::string_view keyword;
  std::string_view description;
  Law (*make)(const ContactSpec&);
  std::span<const LawParam> params;
};

const std::array<Row<NormalLaw>, 2> kNormalLaws{{
    {HertzBrilliantov::keyword, "viscoelastic Hertz, Brilliantov et al. 1996 (A_d in s)",
     [](const ContactSpec& s) -> NormalLaw {
       HertzBrilliantov law{s.dissipation_s, s.clamp_attractive};
       law.validate();
       return law;
     },
     HertzBrilliantov::kParams},
    {LinearDashpot::keyword, "linear spring-dashpot, constant restitution",
     [](const ContactSpec& s) -> NormalLaw {
       LinearDashpot law;
       law.stiffness_n_m = s.stiffness_n_m;
       law.restitution = s.restitution;
       law.clamp_attractive = s.clamp_attractive;
       law.validate();
       return law;
     },
     LinearDashpot::kParams},
}};

const std::array<Row<TangentialLaw>, 3> kTangentialLaws{{
    {HaffWerner::keyword, "viscous friction capped by Coulomb, Haff & Werner 1986",
     [](const ContactSpec& s) -> TangentialLaw {
       HaffWerner law{s.tangential_damping_kg_s, s.friction};
       law.validate();
       return law;
     },
     HaffWerner::kParams},
    {CundallStrack::keyword, "tangential spring and dashpot capped by Coulomb (static friction), Cundall & Strack 1979",
     [](const ContactSpec& s) -> TangentialLaw {
       CundallStrack law{s.tangential_stiffness_ratio, s.tangential_damping_kg_s, s.friction};
       law.validate();
       return law;
     },
     CundallStrack::kParams},
    {Frictionless::keyword, "no tangential force",
     [](const ContactSpec&) -> TangentialLaw { return Frictionless{}; }, Frictionless::kParams},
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
namespace {
template <class Table>
void add_params(const Table& table, std::string_view keyword, std::vector<LawParam>& out) {
  for (const auto& row : table)
    if (keyword.empty() || row.keyword == keyword)
      for (const LawParam& p : row.params) {
        bool seen = false;
        for (const LawParam& q : out) seen = seen || std::string_view(q.key) == p.key;
        if (!seen) out.push_back(p);
      }
}
}  // namespace

std::vector<LawParam> law_params(const ContactSpec& spec, std::initializer_list<std::string_view> also) {
  std::vector<LawParam> out;
  add_params(kNormalLaws, spec.normal, out);
  add_params(kTangentialLaws, spec.tangential, out);
  for (const std::string_view law : also) {
    add_params(kNormalLaws, law, out);
    add_params(kTangentialLaws, law, out);
  }
  return out;
}

const std::vector<LawParam>& all_law_params() {
  static const std::vector<LawParam> all = [] {
    std::vector<LawParam> out;
    add_params(kNormalLaws, "", out);
    add_params(kTangentialLaws, "", out);
    return out;
  }();
  return all;
}

std::string normal_law_keywords() { return keywords(kNormalLaws); }

}  // namespace shakedem
