#include "shakedem/experiment/collision/collision.hpp"

#include <algorithm>
#include <cmath>

#include "shakedem/model/restitution_theory.hpp"
#include "shakedem/engine/simulation.hpp"

namespace shakedem {

PairCoefficients equal_pair(double radius_m, const Material& material) {
  const double r = radius_m;
  const double mass = sphere_mass(r, material.density_kg_m3);
  return {hertz_prefactor(effective_modulus(material, material), 0.5 * r), 0.5 * mass};
}

namespace {

// The theory of `spec`'s collision into `p` (hertz_brilliantov only).
void add_theory(const CollisionSpec& spec, CollisionPoint& p) {
  if (spec.contact.normal != HertzBrilliantov::keyword) return;
  const PairCoefficients pc = equal_pair(spec.radius_m, spec.material);
  const double v = spec.speed_m_s, a_d = spec.contact.dissipation_s;
  p.damping_parameter_a = viscoelastic_damping_parameter(a_d, pc.rho, pc.m_eff, v);
  p.theory = hertz_brilliantov_collision(pc.rho, pc.m_eff, a_d, v, spec.contact.clamp_attractive);
  p.has_theory = true;
}

}  // namespace

CollisionPoint collide_with_theory(const CollisionSpec& spec) {
  CollisionPoint p;
  p.speed_m_s = spec.speed_m_s;
  p.sim = simulate_collision(spec);
  if (!p.sim.interrupted) add_theory(spec, p);
  return p;
}

CollisionColumns to_columns(const std::vector<CollisionPoint>& points) {
  CollisionColumns c;
  for (const CollisionPoint& p : points) {
    c.speed_m_s.push_back(p.speed_m_s);
    c.restitution.push_back(p.sim.restitution);
    c.contact_time_s.push_back(p.sim.contact_time_s);
    c.max_overlap_m.push_back(p.sim.max_overlap_m);
    c.dt_s.push_back(p.sim.dt_s);
    c.steps.push_back(p.sim.steps);
    c.has_theory.push_back(p.has_theory ? 1 : 0);
    c.damping_parameter_a.push_back(p.damping_parameter_a);
    c.theory_restitution.push_back(p.theory.restitution);
    c.theory_contact_time_s.push_back(p.theory.contact_time);
    c.theory_max_overlap_m.push_back(p.theory.max_overlap);
  }
  return c;
}

std::vector<CollisionPoint> from_columns(const CollisionColumns& c) {
  const std::size_t n = c.speed_m_s.size();
  for (std::size_t m : {c.restitution.size(), c.contact_time_s.size(), c.max_overlap_m.size(), c.dt_s.size(),
                        c.steps.size(), c.has_theory.size(), c.damping_parameter_a.size(), c.theory_restitution.size(),
                        c.theory_contact_time_s.size(), c.theory_max_overlap_m.size()})
    if (m != n) throw ParameterError(fmt::format("collision columns: {} speeds but a column of {} values", n, m));
  std::vector<CollisionPoint> points(n);
  for (std::size_t i = 0; i < n; ++i) {
    CollisionPoint& p = points[i];
    p.speed_m_s = c.speed_m_s[i];
    p.sim.restitution = c.restitution[i];
    p.sim.contact_time_s = c.contact_time_s[i];
    p.sim.max_overlap_m = c.max_overlap_m[i];
    p.sim.dt_s = c.dt_s[i];
    p.sim.steps = static_cast<long>(c.steps[i]);
    p.has_theory = c.has_theory[i] != 0;
    p.damping_parameter_a = c.damping_parameter_a[i];
    p.theory = {c.theory_restitution[i], c.theory_contact_time_s[i], c.theory_max_overlap_m[i]};
  }
  return points;
}

CollisionPoint collision_theory(const CollisionSpec& spec) {
  CollisionPoint p;
  p.speed_m_s = spec.speed_m_s;
  try {
    add_theory(spec, p);
  } catch (const ParameterError&) {  // the unclamped grains do not separate: no value
    p = CollisionPoint{};
    p.speed_m_s = spec.speed_m_s;
  }
  return p;
}

CollisionStep collision_step(const CollisionSpec& spec) {
  const PairCoefficients pc = equal_pair(spec.radius_m, spec.material);
  const NormalLaw law = make_normal_law(spec.contact);
  CollisionStep st;
  st.contact_time_s = std::visit([&](const auto& l) { return l.contact_time(pc, spec.speed_m_s); }, law);
  st.damping_time_s = std::visit([&](const auto& l) { return l.damping_time(pc, spec.speed_m_s); }, law);
  st.dt_s = spec.dt_s > 0.0 ? spec.dt_s : std::min(st.contact_time_s / spec.steps_per_contact, 0.05 * st.damping_time_s);
  st.steps = 50.0 * st.contact_time_s / st.dt_s + 1000.0;
  return st;
}

CollisionStep check_collision_step(const CollisionSpec& spec, std::string_view speed_key) {
  const CollisionStep st = collision_step(spec);
  const std::string inputs = fmt::format(
      "{} = {:g} m/s, collision.radius_m = {:g} m, grains.young_pa = {:g} Pa, grains.density_kg_m3 = {:g} kg/m^3, "
      "contact.dissipation_s = {:g} s",
      speed_key, spec.speed_m_s, spec.radius_m, spec.material.young_pa, spec.material.density_kg_m3,
      spec.contact.dissipation_s);
  const auto finite_positive = [](double x) { return x > 0.0 && std::isfinite(x); };
  if (!finite_positive(st.contact_time_s) || !finite_positive(st.dt_s))
    throw ParameterError(fmt::format(
        "{}: give a contact time of {:.3g} s and a time step of {:.3g} s, not finite positive numbers (one of "
        "them is out of the range a double holds): bring it towards its usual scale",
        inputs, st.contact_time_s, st.dt_s));
  if (st.steps <= kMaxCollisionSteps) return st;
  if (spec.dt_s > 0.0)
    throw ParameterError(fmt::format("integrator.dt_s = {:g} s: needs {:.3g} steps for 50 contact times of {:.3g} s "
                                     "(from {}); at most {:g} allowed",
                                     spec.dt_s, st.steps, st.contact_time_s, inputs, kMaxCollisionSteps));
  throw ParameterError(fmt::format(
      "{}: the step dt = {:.3g} s (1/20 of the damping time m_eff / c = {:.3g} s, or the contact time {:.3g} s / "
      "steps_per_contact) needs {:.3g} steps for 50 contact times; at most {:g} allowed (a smaller dissipation)",
      inputs, st.dt_s, st.damping_time_s, st.contact_time_s, st.steps, kMaxCollisionSteps));
}

CollisionResult simulate_collision(const CollisionSpec& spec) {
  require_positive("speed_m_s", spec.speed_m_s, "m/s");
  require_positive("radius_m", spec.radius_m, "m");
  spec.material.validate();
  require_non_negative("dt_s", spec.dt_s, "s");
  require_positive("steps_per_contact", spec.steps_per_contact, "");

  const double r = spec.radius_m;
  const PairCoefficients pc = equal_pair(r, spec.material);

  SimulationOptions opt;
  opt.contact = spec.contact;
  opt.integrator = spec.integrator;
  opt.gear_c0 = spec.gear_c0;
  opt.gravity_m_s2 = 0.0;
  opt.typical_speed_m_s = spec.speed_m_s;
  const NormalLaw law = make_normal_law(spec.contact);
  const CollisionStep step = check_collision_step(spec);
  opt.dt_s = step.dt_s;

  Simulation<2> sim(opt, {spec.material});
  const double v = spec.speed_m_s;
  sim.add_particle(Vec<2>{{-r, 0.0}}, r, 0, Vec<2>{{0.5 * v, 0.0}});
  sim.add_particle(Vec<2>{{r, 0.0}}, r, 0, Vec<2>{{-0.5 * v, 0.0}});
  sim.initialize();

  // The raw (unclamped) law value tells when the clamped force reaches zero.
  NormalLaw raw = law;
  std::visit([](auto& l) { l.clamp_attractive = false; }, raw);
  const bool clamp = std::visit([](const auto& l) { return l.clamp_attractive; }, law);

  auto end_indicator = [&](const Simulation<2>& s) {
    const double xi = s.overlap(0, 1);
    if (!clamp || xi <= 0.0) return xi;
    const double rate = s.state().vel[0] - s.state().vel[1];  // approach rate along +x
    return std::visit([&](const auto& l) { return l.force(pc, xi, rate); }, raw);
  };

  CollisionResult res;
  res.dt_s = opt.dt_s;
  double prev = end_indicator(sim);  // 0 at t = 0: the grains just touch
  double t_end = -1.0;
  // 50 contact times, at most kMaxCollisionSteps (check_collision_step).
  const double steps_needed = step.steps;
  const long max_steps = static_cast<long>(steps_needed);
  sim.run(max_steps, [&](const Simulation<2>& s) {
    res.max_overlap_m = std::max(res.max_overlap_m, s.overlap(0, 1));
    const double g = end_indicator(s);
    if (s.step_count() > 1 && prev > 0.0 && g <= 0.0 && t_end < 0.0) {
      t_end = s.time() - s.dt() * g / (g - prev);
    }
    prev = g;
    if (spec.interrupted && spec.interrupted->load(std::memory_order_relaxed)) {
      res.interrupted = true;
      return false;
    }
    return s.overlap(0, 1) > 0.0 || t_end < 0.0;  // run on until the grains are apart
  });
  res.steps = sim.step_count();
  if (res.interrupted) return res;
  if (t_end < 0.0) throw SimulationError("collide: the grains did not separate within 50 contact times");
  res.contact_time_s = t_end;
  const double v_after = sim.state().vel[1] - sim.state().vel[0];  // separation speed
  res.restitution = v_after / v;
  return res;
}

}  // namespace shakedem
