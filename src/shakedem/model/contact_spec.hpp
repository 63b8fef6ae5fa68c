// What a contact model is made of, before its laws are built: the keywords
// and every law's parameters (ContactSpec, as a scenario's [contact] holds
// them), the pair coefficients a law is evaluated with, and the schema rows
// in which each law lists the parameters it reads (LawParam).
#pragma once

#include <string>

namespace shakedem {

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

// What a normal law may need about one contact, computed by the caller.
struct PairCoefficients {
  double rho;    // Hertz prefactor (4/3) E* sqrt(R_eff) [N / m^(3/2)]
  double m_eff;  // effective mass m_i m_j / (m_i + m_j) [kg]; m_i for a wall
};

// One parameter a law reads: its key under [contact], its unit (SI; "" for
// dimensionless or a flag), its field of ContactSpec (a number or a flag;
// neither: a key of the scenario, not of ContactSpec, e.g. restitution given
// at a reference speed), and its help text. A law lists its parameters in
// `static constexpr LawParam kParams[]`; the scenario's [contact] keys, their
// help and the refusal of keys no law in use reads come from these lists.
struct LawParam {
  const char* key;
  const char* unit;
  double ContactSpec::*number;
  bool ContactSpec::*flag;
  const char* help;
};

// The rows that several laws share.
inline constexpr LawParam kRestitutionParam{
    "restitution", "", nullptr, nullptr,
    "hertz_brilliantov: restitution at restitution_speed_m_s, converted to A_d (0 = use dissipation_s); "
    "linear_dashpot: its constant restitution"};
inline constexpr LawParam kClampParam{"clamp_attractive", "", nullptr, &ContactSpec::clamp_attractive,
                                      "normal force = max(F_n, 0)"};
inline constexpr LawParam kFrictionParam{"friction", "", &ContactSpec::friction, nullptr,
                                         "haff_werner, cundall_strack: Coulomb mu"};
inline constexpr LawParam kTangentialDampingParam{"tangential_damping_kg_s", "kg/s",
                                                  &ContactSpec::tangential_damping_kg_s, nullptr,
                                                  "haff_werner, cundall_strack: gamma_t"};

}  // namespace shakedem
