#include "shakedem/io/lammps_export.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "shakedem/base/error.hpp"
#include "shakedem/base/escape.hpp"
#include "shakedem/engine/steps.hpp"
#include "shakedem/model/material.hpp"

namespace shakedem {

namespace {


// Shortest round-trip text of a number: what LAMMPS reads back is the double written.
std::string num(double v) { return fmt::format("{}", v); }


// The laws LAMMPS' pair_style granular can carry, and their coefficients for one kind
// of contact (grain-grain or grain-wall).
struct LawMap {
  double young_input;   // E given to hertz/material [Pa]
  double eta_n0;        // damping viscoelastic's eta_n0 [1/(s m)]
  double x_gamma_t;     // tangential damping as a multiple of the normal one [-]
  double kt_input;      // mindlin's k_t [Pa] (cundall_strack only)
  std::string tangential;  // "linear_nohistory" or "mindlin"
};

// Which contact laws the export carries over; anything else is refused by key.
void check_laws(const ContactSpec& c, const std::string& integrator) {
  if (c.normal != "hertz_brilliantov")
    keyword_fail("contact.normal", c.normal,
                 "export lammps maps hertz_brilliantov only (pair_style granular hertz/material with damping "
                 "viscoelastic)");
  if (c.tangential != "haff_werner" && c.tangential != "cundall_strack" && c.tangential != "frictionless")
    keyword_fail("contact.tangential", c.tangential,
                 "export lammps maps haff_werner, cundall_strack and frictionless");
  if (integrator != "gear5" && integrator != "velocity_verlet")
    keyword_fail("integrator.kind", integrator, "export lammps maps gear5 and velocity_verlet (both become "
                                                "LAMMPS' velocity Verlet, fix nve/sphere)");
}

// Coefficients for contacts of effective radius r_eff, effective mass m_eff, whose
// tangential damping is matched at the overlap xi_ref [m]. E* = Y / (2 (1 - nu^2)).
//   elastic: (4/3) E_eff sqrt(R_eff) xi^(3/2); LAMMPS' pair E_eff from E = Y is E*; its
//     fix wall/gran (29 Sep 2021) computes E / (2 (1 - nu)) instead: E_wall = Y / (1 + nu).
//   damping: shakedem (4/3) E* A_d sqrt(R_eff xi) xi' = LAMMPS eta_n0 m_eff sqrt(R_eff xi) xi'
//     -> eta_n0 = (4/3) E* A_d / m_eff.
//   haff_werner gamma_t: LAMMPS' eta_t = x eta_n0 m_eff sqrt(R_eff xi); x makes eta_t = gamma_t at xi_ref.
//   cundall_strack k_t = kappa k_n = kappa 2 E* sqrt(R_eff xi): mindlin's k_t a with k_t = 2 kappa E*.
LawMap law_map(const Material& mat, const ContactSpec& c, double r_eff, double m_eff, double xi_ref, bool wall) {
  const double estar = effective_modulus(mat, mat);
  LawMap l;
  l.young_input = wall ? mat.young_pa / (1.0 + mat.poisson) : mat.young_pa;
  l.eta_n0 = 4.0 / 3.0 * estar * c.dissipation_s / m_eff;
  const double eta_n_ref = l.eta_n0 * m_eff * std::sqrt(r_eff * xi_ref);
  l.x_gamma_t = c.tangential == "frictionless" || !(eta_n_ref > 0.0) ? 0.0 : c.tangential_damping_kg_s / eta_n_ref;
  l.kt_input = 2.0 * c.tangential_stiffness_ratio * estar;
  l.tangential = c.tangential == "cundall_strack" ? "mindlin" : "linear_nohistory";
  return l;
}

std::string granular_model(const LawMap& l, const Material& mat, const ContactSpec& c) {
  const double mu = c.tangential == "frictionless" ? 0.0 : c.friction;
  std::string t = l.tangential == "mindlin"
                      ? fmt::format("tangential mindlin {} {} {}", num(l.kt_input), num(l.x_gamma_t), num(mu))
                      : fmt::format("tangential linear_nohistory {} {}", num(l.x_gamma_t), num(mu));
  return fmt::format("hertz/material {} {} {} {} damping viscoelastic{}", num(l.young_input), num(l.eta_n0),
                     num(mat.poisson), t, c.clamp_attractive ? " limit_damping" : "");
}

// The floor's motion s(t) as LAMMPS variables (time = elapsed*dt from the run's start).
// Without an envelope or chirp, fix wall/gran's own wiggle is exact; else a region
// plane moved by the variable (fix wall/gran/region; its velocity is LAMMPS' difference
// of the region's displacement over one step).
struct FloorMotion {
  bool wiggle_fix = false;
  double wiggle_amplitude = 0, wiggle_period = 0, rest_height = 0;  // plane at rest_height, wiggle A'
  std::string variables;  // v_shk_t, v_shk_s
};

FloorMotion floor_motion(const Drive& drive, double base_height) {
  FloorMotion f;
  const double a = drive.amplitude_m(), f0 = drive.frequency_hz(0.0);
  const double rate = drive.frequency_hz(1.0) - f0, ramp = drive.ramp_time_s();
  const std::string kind(drive.keyword());
  f.variables = "variable shk_t equal elapsed*dt\n";
  if (kind == "none") {
    f.variables += "variable shk_s equal 0\n";
    f.wiggle_fix = true;
    f.rest_height = base_height;
    return f;
  }
  const std::string phase = rate != 0.0 ? fmt::format("2*PI*({}*v_shk_t+0.5*{}*v_shk_t^2)", num(f0), num(rate))
                                        : fmt::format("2*PI*{}*v_shk_t", num(f0));
  // The carriers of geometry/drive.hpp's table, each by name: a drive added
  // there is refused here until its motion is written out.
  std::string carrier;
  if (kind == "wiggle")
    carrier = fmt::format("{}*(1-cos({}))", num(a), phase);
  else if (kind == "sinusoid" || kind == "chirp")
    carrier = fmt::format("{}*cos({})", num(a), phase);
  else
    throw ParameterError(fmt::format("drive.kind = \"{}\": export lammps writes the drives none, sinusoid, wiggle "
                                     "and chirp, not this one",
                                     kind));
  const std::string envelope =
      ramp > 0.0 ? fmt::format("((v_shk_t<{0})*0.5*(1-cos(PI*v_shk_t/{0}))+(v_shk_t>={0}))", num(ramp)) : "1";
  f.variables += fmt::format("variable shk_s equal {}*{}\n", envelope, carrier);
  if (ramp == 0.0 && rate == 0.0 && (kind == "wiggle" || kind == "sinusoid")) {
    // wiggle: z = z0 + A' (1 - cos w t). sinusoid A cos(w t) = A + (-A)(1 - cos w t).
    f.wiggle_fix = true;
    f.wiggle_amplitude = kind == "wiggle" ? a : -a;
    f.rest_height = base_height + (kind == "wiggle" ? 0.0 : a);
    f.wiggle_period = 1.0 / f0;
  }
  return f;
}

// The data file: atoms (id type diameter density x y z), zero velocities.
std::string data_file(const std::string& title, int dimension, const std::vector<std::array<double, 3>>& pos,
                      const std::vector<double>& radius, double density, const std::array<double, 6>& box) {
  std::string d = fmt::format("LAMMPS data file: {}\n\n{} atoms\n1 atom types\n\n", title, pos.size());
  d += fmt::format("{} {} xlo xhi\n{} {} ylo yhi\n{} {} zlo zhi\n\nAtoms # sphere\n\n", num(box[0]), num(box[1]),
                   num(box[2]), num(box[3]), num(box[4]), num(box[5]));
  for (std::size_t i = 0; i < pos.size(); ++i)
    d += fmt::format("{} 1 {} {} {} {} {}\n", i + 1, num(2.0 * radius[i]), num(density), num(pos[i][0]),
                     num(pos[i][1]), dimension == 2 ? "0" : num(pos[i][2]));
  return d;
}

// The commands every deck shares: units, atoms, masses, laws, gravity, integrator, neighbours.
std::string common_head(int dimension, double first_mass, const std::string& pair_model, double gravity, double dt,
                        double skin, bool disc_inertia) {
  const char* up = dimension == 2 ? "0 -1 0" : "0 0 -1";
  std::string s;
  s += "units si\n";
  s += fmt::format("dimension {}\n", dimension);
  s += "atom_style sphere\natom_modify map array\n";
  // Fixed sides; the vertical boundary shrink-wraps with the grains (m: never smaller than the data file's box).
  s += dimension == 2 ? "boundary f m p\n" : "boundary f f m\n";
  s += "newton off\ncomm_modify vel yes\n";
  s += "read_data data.shakedem\n";
  // shakedem's mass is the sphere's, m = (4/3) pi R^3 density, for discs too; so is what
  // read_data gives this LAMMPS in 2D. The deck prints grain 1's mass to check it.
  s += fmt::format("print \"shakedem-export: mass 1 $(mass[1]:%.12g) kg (shakedem: {:.12g} kg)\"\n", first_mass);
  s += "velocity all set 0 0 0\n";
  s += "pair_style granular\n";
  s += fmt::format("pair_coeff * * {}\n", pair_model);
  s += fmt::format("fix shk_gravity all gravity {} vector {}\n", num(gravity), up);
  s += fmt::format("fix shk_nve all nve/sphere{}\n", disc_inertia ? " disc" : "");
  if (dimension == 2) s += "fix shk_2d all enforce2d\n";
  s += fmt::format("neighbor {} bin\nneigh_modify delay 0 every 1 check yes\n", num(skin));
  s += fmt::format("timestep {}\n", num(dt));
  return s;
}

std::string floor_commands(const FloorMotion& f, const std::string& wall_model, int dimension) {
  const char* axis = dimension == 2 ? "y" : "z";
  std::string s = f.variables;
  if (f.wiggle_fix)
    return s + fmt::format("fix shk_floor all wall/gran granular {} {}plane {} NULL{}\n", wall_model, axis,
                           num(f.rest_height),
                           f.wiggle_period > 0.0 ? fmt::format(" wiggle {} {} {}", axis, num(f.wiggle_amplitude),
                                                               num(f.wiggle_period))
                                                 : "");
  const std::string normal = dimension == 2 ? "0 1 0" : "0 0 1";
  const std::string move = dimension == 2 ? "NULL v_shk_s NULL" : "NULL NULL v_shk_s";
  const std::string point = dimension == 2 ? fmt::format("0 {} 0", num(f.rest_height))
                                           : fmt::format("0 0 {}", num(f.rest_height));
  s += fmt::format("region shk_floor plane {} {} side in move {} units box\n", point, normal, move);
  s += fmt::format("fix shk_floor all wall/gran/region granular {} region shk_floor\n", wall_model);
  return s;
}

long long steps_of(double duration_s, double dt) {
  const std::int64_t steps = steps_in(duration_s, dt);
  if (steps < 0) parameter_fail("duration_s", duration_s, "s", "must give at most 2^53 steps");
  return steps;
}

std::string integrator_note(const std::string& integrator) {
  return integrator == "gear5"
             ? "integrator: shakedem's Gear-5 predictor-corrector becomes LAMMPS' velocity Verlet (fix nve/sphere), "
               "second order: trajectories differ by O(dt^2) per unit time; `shakedem run --integrator "
               "velocity_verlet` (or `[integrator] kind = \"velocity_verlet\"`) gives the same integrator"
             : "integrator: velocity Verlet in both";
}

}  // namespace

LammpsDeck lammps_column_deck(const Scenario& s, const Drive& drive, double duration_s) {
  const ColumnSpec& c = s.model.column;
  const SimulationOptions& sim = s.model.sim;
  check_laws(sim.contact, sim.integrator);
  const int dim = s.model.dimension;
  const int n = c.balls;
  const double r = c.radius_m, m = sphere_mass(r, c.material.density_kg_m3), g = sim.gravity_m_s2;
  const std::vector<double> xi = column_equilibrium_overlaps(c, g);
  LammpsDeck deck;
  // Positions as build_column places them: on the plate's axis, at the equilibrium overlaps.
  std::vector<std::array<double, 3>> pos;
  const double plate0 = c.plate_height_m + drive.at(0.0).position_m;
  double y = plate0;
  for (int k = 0; k < n; ++k) {
    y += (k == 0 ? r : 2.0 * r) - xi[static_cast<std::size_t>(k)];
    pos.push_back(dim == 2 ? std::array<double, 3>{0.0, y, 0.0} : std::array<double, 3>{0.0, 0.0, y});
  }
  const double half = r + c.tube_clearance_m, a = drive.amplitude_m();
  const double lo = c.plate_height_m - 2.0 * a - r, hi = y + 2.0 * r;
  const std::array<double, 6> box = dim == 2 ? std::array<double, 6>{-2 * half, 2 * half, lo, hi, -0.5, 0.5}
                                             : std::array<double, 6>{-2 * half, 2 * half, -2 * half, 2 * half, lo, hi};
  deck.data = data_file(fmt::format("shakedem column of {} grains (R = {} m)", n, num(r)), dim, pos,
                        std::vector<double>(pos.size(), r), c.material.density_kg_m3, box);
  // Tangential damping matched at the static overlap of the top contact (pairs) and of the plate (walls).
  const LawMap pair = law_map(c.material, sim.contact, 0.5 * r, 0.5 * m, xi.back(), false);
  const LawMap wall = law_map(c.material, sim.contact, r, m, xi.front(), true);
  const std::string wall_model = granular_model(wall, c.material, sim.contact);
  const FloorMotion floor = floor_motion(drive, c.plate_height_m);
  deck.steps = steps_of(duration_s, sim.dt_s);
  const std::string up = dim == 2 ? "y" : "z";

  std::string in = fmt::format(
      "# shakedem export lammps: the column of {} grains ({}D), drive {} A = {} m, f = {} Hz{}, {} s = {} steps of "
      "{} s\n# Scenario: {}. Mapping: docs/lammps.md. Target: LAMMPS 29 Sep 2021 (Debian 12).\n",
      n, dim, drive.keyword(), num(a), num(drive.frequency_hz(0.0)),
      drive.ramp_time_s() > 0.0 ? fmt::format(", envelope {} s", num(drive.ramp_time_s())) : "", num(duration_s),
      deck.steps, num(sim.dt_s), escape::lammps_comment(s.source));
  in += common_head(dim, m, granular_model(pair, c.material, sim.contact), g, sim.dt_s,
                    sim.skin_fraction * r, c.inertia == InertiaShape::disc);
  in += floor_commands(floor, wall_model, dim);
  if (c.tube) {
    in += fmt::format("fix shk_tube_x all wall/gran granular {} xplane {} {}\n", wall_model, num(-half), num(half));
    if (dim == 3)
      in += fmt::format("fix shk_tube_y all wall/gran granular {} yplane {} {}\n", wall_model, num(-half), num(half));
  }
  // Separation (shakedem's criterion): the gap between the top grain and the one below (the
  // plate for one grain) opens, > 0.
  if (n >= 2)
    in += fmt::format("variable shk_gap equal sqrt((x[{0}]-x[{1}])^2+(y[{0}]-y[{1}])^2+(z[{0}]-z[{1}])^2)-{2}\n",
                      n, n - 1, num(2.0 * r));
  else
    in += fmt::format("variable shk_gap equal {}[1]-{}-({}+v_shk_s)\n", up, num(r), num(c.plate_height_m));
  in += fmt::format("variable shk_top equal {}[{}]\n", up, n);
  in += "thermo_style custom step time v_shk_top v_shk_gap\nthermo_modify lost error format float %.12g\n";
  in += fmt::format("thermo {}\n", std::max<long long>(1, deck.steps / 20));
  in += "fix shk_halt all halt 1 v_shk_gap > 0.0 error soft message no\n";
  in += fmt::format("run {}\n", deck.steps);
  in += "variable shk_open equal v_shk_gap>0.0\n";
  in += "if \"${shk_open} == 1\" then \"print 'shakedem-export: separated 1 t_s $(time:%.12g)'\" else "
        "\"print 'shakedem-export: separated 0'\"\n";
  deck.input = in;
  deck.ending = "Its last line is `shakedem-export: separated 1 t_s <time>` (the top grain left the one below, "
                "as shakedem's run.json separation_time_s) or `shakedem-export: separated 0`.";
  deck.notes.push_back(integrator_note(sim.integrator));
  if (!floor.wiggle_fix)
    deck.notes.push_back("drive: envelope or chirp: the plate is a region plane moved by a variable; LAMMPS takes "
                         "its velocity from the displacement over one step (first order in dt)");
  if (sim.contact.tangential != "frictionless")
    deck.notes.push_back(fmt::format(
        "tangential: {} becomes LAMMPS' {}, whose damping grows as sqrt(overlap); matched at the static overlaps "
        "(top contact {:.4g} m, plate {:.4g} m). On the column's axis it never acts",
        sim.contact.tangential, pair.tangential, xi.back(), xi.front()));
  return deck;
}

LammpsDeck lammps_bed_deck(const BedModel& bm, const SettledBed& settled, const Drive& drive, double duration_s,
                           double output_interval_s) {
  const BedSpec& b = bm.bed;
  const SimulationOptions& sim = bm.sim;
  check_laws(sim.contact, sim.integrator);
  const int dim = settled.dimension;
  const std::size_t n = settled.size();
  if (n == 0) throw ParameterError("bed: the settled bed has no grains");
  const bool cylinder = b.container == "cylinder";
  const double shift = cylinder ? 0.5 * b.width_m : 0.0;  // LAMMPS' zcylinder is about the z axis
  std::vector<std::array<double, 3>> pos(n);
  double top = 0.0, rsum = 0.0, rmax = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < dim; ++d) pos[i][static_cast<std::size_t>(d)] = settled.pos[static_cast<std::size_t>(d) * n + i];
    if (dim == 3) pos[i][0] -= shift, pos[i][1] -= shift;
    top = std::max(top, settled.z(i) + settled.radius[i]);
    rsum += settled.radius[i];
    rmax = std::max(rmax, settled.radius[i]);
  }
  const double rmean = rsum / static_cast<double>(n), a = drive.amplitude_m(), g = sim.gravity_m_s2;
  const double rho = b.material.density_kg_m3, m = sphere_mass(rmean, rho);
  const double w = b.width_m;
  const double lo = -2.0 * a - rmax, hi = top + 2.0 * rmax;
  const std::array<double, 6> box = dim == 2 ? std::array<double, 6>{-rmax, w + rmax, lo, hi, -0.5, 0.5}
                                             : std::array<double, 6>{-rmax - shift, w + rmax - shift, -rmax - shift,
                                                                     w + rmax - shift, lo, hi};
  LammpsDeck deck;
  deck.data = data_file(fmt::format("shakedem bed of {} grains", n), dim, pos, settled.radius, rho, box);
  // The static overlap of a contact carrying one mean grain's weight: the reference of the tangential match.
  const double estar = effective_modulus(b.material, b.material);
  const auto overlap = [&](double r_eff) { return std::cbrt(std::pow(m * g / hertz_prefactor(estar, r_eff), 2.0)); };
  const LawMap pair = law_map(b.material, sim.contact, 0.5 * rmean, 0.5 * m, overlap(0.5 * rmean), false);
  const LawMap wall = law_map(b.material, sim.contact, rmean, m, overlap(rmean), true);
  const std::string wall_model = granular_model(wall, b.material, sim.contact);
  const FloorMotion floor = floor_motion(drive, 0.0);
  deck.steps = steps_of(duration_s, sim.dt_s);
  const std::string up = dim == 2 ? "y" : "z";
  std::string in = fmt::format(
      "# shakedem export lammps: a bed of {} grains ({}D, {}), drive {} A = {} m, f = {} Hz{}, {} s = {} steps of "
      "{} s\n# Mapping: docs/lammps.md. Target: LAMMPS 29 Sep 2021 (Debian 12).\n",
      n, dim, b.container, drive.keyword(), num(a), num(drive.frequency_hz(0.0)),
      drive.ramp_time_s() > 0.0 ? fmt::format(", envelope {} s", num(drive.ramp_time_s())) : "", num(duration_s),
      deck.steps, num(sim.dt_s));
  in += common_head(dim, sphere_mass(settled.radius[0], rho), granular_model(pair, b.material, sim.contact), g, sim.dt_s, sim.skin_fraction * rmax,
                    false);
  in += floor_commands(floor, wall_model, dim);
  if (cylinder) {
    in += fmt::format("fix shk_side all wall/gran granular {} zcylinder {}\n", wall_model, num(0.5 * w));
  } else {
    in += fmt::format("fix shk_side_x all wall/gran granular {} xplane 0 {}\n", wall_model, num(w));
    if (dim == 3) in += fmt::format("fix shk_side_y all wall/gran granular {} yplane 0 {}\n", wall_model, num(w));
  }
  // The bed's centre-of-mass height every output interval (bed.csv's com_height_m is its period mean).
  const long long every = std::max<long long>(1, steps_of(output_interval_s, sim.dt_s));
  in += "compute shk_com all com\n";
  in += fmt::format("variable shk_com equal c_shk_com[{}]\n", dim);
  in += "fix shk_series all print " + std::to_string(every) +
        " \"$(time:%.12g) $(v_shk_s:%.12g) $(v_shk_com:%.12g)\" file bed_series.txt screen no title "
        "\"# time_s floor_m com_height_m\"\n";
  in += fmt::format("thermo {}\nthermo_style custom step time v_shk_com\nthermo_modify lost error format float %.12g\n",
                    std::max<long long>(1, deck.steps / 20));
  in += fmt::format("run {}\n", deck.steps);
  in += "print 'shakedem-export: bed done (bed_series.txt)'\n";
  deck.input = in;
  deck.ending = "It writes bed_series.txt (time [s], floor position [m], centre-of-mass height [m]; shakedem's "
                "bed.csv has the period means of the height) and ends with `shakedem-export: bed done`.";
  deck.notes.push_back(integrator_note(sim.integrator));
  if (b.radius_max_m > b.radius_m)
    deck.notes.push_back(fmt::format("polydisperse: LAMMPS' eta_n0 is one number per pair of types; it is set for "
                                     "the mean radius {:.4g} m (damping of other pairs off by their m_eff ratio)",
                                     rmean));
  if (sim.contact.tangential != "frictionless")
    deck.notes.push_back(fmt::format("tangential: {} becomes LAMMPS' {}, whose damping grows as sqrt(overlap); "
                                     "matched at the overlap under one grain's weight",
                                     sim.contact.tangential, pair.tangential));
  if (!floor.wiggle_fix)
    deck.notes.push_back("drive: envelope or chirp: the floor is a region plane moved by a variable; LAMMPS takes "
                         "its velocity from the displacement over one step (first order in dt)");
  return deck;
}

}  // namespace shakedem
