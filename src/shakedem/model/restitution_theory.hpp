// Head-on collision of two grains under the viscoelastic Hertz law, in theory.
//
// With xi the overlap, m_eff xi'' = -rho (xi^(3/2) + A_d sqrt(xi) xi'), xi(0) = 0,
// xi'(0) = v. Scaling xi = x0 x, t = t0 tau with
//   x0 = (m_eff v^2 / rho)^(2/5) [m],  t0 = x0 / v [s]
// leaves  x'' = -sqrt(x) (x + a x'),  x(0) = 0, x'(0) = 1,  with one parameter
//   a = A_d (rho / m_eff)^(2/5) v^(1/5)   (Schwager & Poschel, PRE 57, 650 (1998)),
// so the restitution epsilon depends on a alone. For small a,
//   epsilon = 1 - C1 a + ...,  C1 = 2 * 0.4 (5/4)^(3/5) B(3/5, 3/2) = 1.15344.
// viscoelastic_collision() integrates the scaled equation (classical RK4, fine
// step, linear interpolation of the end event); the closed forms below give the
// elastic limit exactly.
#pragma once

namespace shakedem {

struct HertzScales {
  double length_m;  // x0
  double time_s;    // t0
};
HertzScales hertz_scales(double rho, double m_eff, double speed_m_s);

// a = A_d (rho/m_eff)^(2/5) v^(1/5) [-]
double viscoelastic_damping_parameter(double dissipation_s, double rho, double m_eff, double speed_m_s);

// Elastic (A_d = 0) closed forms, in units of t0 and x0:
//   contact time 2 * 0.4 (5/4)^(2/5) B(2/5, 1/2) = 3.21807, max overlap (5/4)^(2/5) = 1.09336.
double elastic_contact_time_scaled();
double elastic_max_overlap_scaled();
// First-order coefficient C1 of epsilon = 1 - C1 a.
double restitution_first_order_coefficient();

struct CollisionOutcome {
  double restitution;   // -(final normal relative velocity) / (impact velocity)
  double contact_time;  // duration of non-zero force
  double max_overlap;
};

// Scaled collision (units x0, t0). clamp: the force is max(F, 0) and the contact
// ends when it reaches zero; unclamped: when the overlap returns to zero.
CollisionOutcome viscoelastic_collision(double a, bool clamp_attractive);

// The same in SI units: restitution [-], contact_time [s], max_overlap [m].
CollisionOutcome hertz_brilliantov_collision(double rho, double m_eff, double dissipation_s, double speed_m_s,
                                             bool clamp_attractive);

// The A_d [s] that gives restitution e at impact speed v (bisection on a, where
// epsilon(a) decreases monotonically). Throws ParameterError for e outside (0, 1].
double dissipation_for_restitution(double restitution, double rho, double m_eff, double speed_m_s,
                                   bool clamp_attractive);

}  // namespace shakedem
