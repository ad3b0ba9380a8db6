#include "liggghts/deck_writer.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <regex>

#include <fmt/format.h>

#include "core/contact_law.hpp"
#include "core/eepa.hpp"
#include "core/error.hpp"

namespace graincal::liggghts {
namespace {

constexpr double kPi = std::numbers::pi;
// The side wall and the base are primitives (a 3840-triangle STL side wall ran 1.7 times slower
// on the 100 mm bed); only the piston is a mesh, because it must move.
constexpr double kPerturbationStep_m = 1e-7;  // a perturbation replicate's higher piston start

std::string n(double value) { return number(value, "value"); }

// Shared preamble: box, units, neighbour settings.
std::string preamble(const Scenario& s, double box_top_m, bool create_box) {
  const double half = s.apparatus.diameter_m / 2 + 2 * s.sizes.max_radius_m();
  const double bottom = -2 * s.sizes.max_radius_m();
  std::string out;
  out += "# graincal oedometer deck (generated; do not edit)\n";
  out += "atom_style granular\n";
  out += "atom_modify map array sort 0 0\n";
  out += "boundary f f f\n";
  out += "newton off\n";
  out += "communicate single vel yes\n";
  out += "units si\n";
  out += "processors * * 1\n";  // liggghts_inputs/README.md pitfall 11: never split the tall axis
  if (create_box) {
    out += fmt::format("region domain block {} {} {} {} {} {} units box\n", n(-half), n(half), n(-half), n(half),
                       n(bottom), n(box_top_m));
    out += "create_box 2 domain\n";
  } else {
    out += "read_data packing.data\n";
  }
  out += fmt::format("neighbor {} bin\n", n(0.25 * s.sizes.min_radius_m()));
  out += "neigh_modify delay 0\n";
  out += "hard_particles yes\n";  // liggghts_inputs/README.md pitfall 1: steel walls exceed the soft-particle limit
  return out;
}

}  // namespace

std::string contact_model(const ContactLaw& law) {
  return fmt::format("model {} tangential history{} rolling_friction cdt", law.plasticity_ratio > 0 ? "edinburgh" : "hertz",
                     law.cohesion_energy_density_j_m3 > 0 ? " cohesion sjkr" : "");
}

namespace {

// The wall-wall entry (22) of a pair matrix never acts; it repeats the particle-wall value.
std::string pair_matrix(double pp, double pw) { return fmt::format("2 {} {} {} {}", n(pp), n(pw), n(pw), n(pw)); }

// Type 1: grain, type 2: wall steel. Pair matrices are (11 12 21 22).
// law.plasticity_ratio > 0 switches the normal model to edinburgh (EEPA) with the unloading
// stiffness k2 = k1 / (1 - lambda_p) on every pair, no adhesion, exponents 1.5 (Hertz loading),
// and the restitution and rolling friction that give Hertz's damping and CDT torque at the
// reference overlap (edinburgh_pair_properties).
// law.cohesion_energy_density_j_m3 > 0 adds SJKR cohesion on every pair.
std::string material_block(const MaterialSet& m, double timestep, const ContactLaw& law = {},
                           double reference_overlap_m = 0) {
  const double plasticity_ratio = law.plasticity_ratio;
  const bool eepa = plasticity_ratio > 0;
  MaterialSet contact = m;  // EEPA takes the restitution and rolling friction of Hertz's at the reference overlap
  if (eepa) {
    contact.particle_particle = edinburgh_pair_properties(m.particle_particle, reference_overlap_m);
    contact.particle_wall = edinburgh_pair_properties(m.particle_wall, reference_overlap_m);
  }
  std::string out = material_property_lines(contact);
  if (eepa) {
    if (plasticity_ratio >= 1) throw ConfigError(fmt::format("contact_plasticity_ratio {} must be below 1", plasticity_ratio));
    out += eepa_property_lines(1 / (1 - plasticity_ratio));
  }
  if (law.cohesion_energy_density_j_m3 > 0) out += cohesion_property_line(law.cohesion_energy_density_j_m3);
  out += fmt::format("pair_style gran {}\n", contact_model(law));
  out += "pair_coeff * *\n";
  out += fmt::format("timestep {}\n", n(timestep));
  return out;
}


std::string walls_block(const Scenario& s, const ContactLaw& law = {}) {
  const std::string model = contact_model(law);
  std::string out;
  out += fmt::format("fix base all wall/gran {} primitive type 2 zplane 0.0 store_force yes\n", model);
  out += fmt::format("fix side all wall/gran {} primitive type 2 zcylinder {} 0.0 0.0 store_force yes\n", model,
                     n(s.apparatus.diameter_m / 2));
  return out;
}
// Gravity and the two primitive walls, defined once per deck (clump decks keep the fill's).
std::string gravity_and_walls(const Scenario& s, const ContactLaw& law = {}) {
  return "fix gravi all gravity 9.81 vector 0.0 0.0 -1.0\n" + walls_block(s, law);
}

// Diagnostics common to both stages.
std::string computes_block() {
  std::string out;
  out += "compute rad all property/atom radius\n";  // liggghts_inputs/README.md pitfall 3: radius is not an atom variable
  out += "variable ztop atom z+c_rad\n";
  out += "compute bedtop all reduce max v_ztop\n";
  out += "compute fbase all reduce sum f_force_base[3]\n";
  out += "compute fwallz all reduce sum f_force_side[3]\n";
  // Radial component of the side-wall force on each grain (negative: it points inwards).
  out += "variable fwallr atom (f_force_side[1]*x+f_force_side[2]*y)/sqrt(x*x+y*y+1e-30)\n";
  out += "compute fwallr all reduce sum v_fwallr\n";
  out += "variable ke equal ke\n";
  out += "variable bt equal c_bedtop\n";
  out += "variable fb equal c_fbase\n";
  out += "variable fwz equal c_fwallz\n";
  out += "variable fwr equal -c_fwallr\n";
  out += "variable natoms equal atoms\n";
  out += "thermo_style custom step atoms ke c_bedtop\n";
  out += "thermo 100000\n";
  out += "thermo_modify lost error norm no\n";  // lost atoms end the run with an ERROR line
  return out;
}

long steps_for(double seconds, double dt) { return std::max(1L, std::lround(seconds / dt)); }

std::string piston_stl(double radius_m) {
  std::string out = "solid piston\n";
  for (int k = 0; k < kPistonMeshSegments; ++k) {
    const double a = 2 * kPi * k / kPistonMeshSegments, b = 2 * kPi * (k + 1) / kPistonMeshSegments;
    // Normal points down, into the bed.
    out += " facet normal 0 0 -1\n  outer loop\n   vertex 0 0 0\n";
    out += fmt::format("   vertex {} {} 0\n   vertex {} {} 0\n", n(radius_m * std::cos(b)), n(radius_m * std::sin(b)),
                       n(radius_m * std::cos(a)), n(radius_m * std::sin(a)));
    out += "  endloop\n endfacet\n";
  }
  out += "endsolid piston\n";
  return out;
}

bool is_prime(std::uint64_t n) {
  if (n < 2) return false;
  for (std::uint64_t d = 2; d * d <= n; ++d)
    if (n % d == 0) return false;
  return true;
}

}  // namespace

std::uint64_t prime_seed(std::uint32_t packing_seed, int stream) {
  std::uint64_t n = 10007 + static_cast<std::uint64_t>(packing_seed) * 7919 + static_cast<std::uint64_t>(stream) * 104729;
  while (!is_prime(n)) ++n;
  return n;
}

std::string run_until(const std::string& label, long chunk, long max_chunks, const std::string& condition) {
  std::string out;
  out += fmt::format("variable {}_i loop {}\n", label, max_chunks);
  out += fmt::format("label {}_top\n", label);
  out += fmt::format("run {} pre no post no\n", chunk);
  out += fmt::format("if \"{}\" then \"jump SELF {}_done\"\n", condition, label);
  out += fmt::format("next {}_i\n", label);
  out += fmt::format("jump SELF {}_top\n", label);
  out += fmt::format("label {}_done\n", label);
  out += fmt::format("variable {}_i delete\n", label);
  return out;
}

std::string cohesion_property_line(double energy_density_j_m3) {
  return fmt::format("fix mcoh all property/global cohesionEnergyDensity peratomtypepair {}\n",
                     pair_matrix(energy_density_j_m3, energy_density_j_m3));
}

std::string eepa_property_lines(double k2_over_k1) {
  std::string out;
  out += fmt::format("fix m6 all property/global UnloadingStiffness peratomtypepair {}\n", pair_matrix(k2_over_k1, k2_over_k1));
  out += "fix m7 all property/global coefficientAdhesionStiffness peratomtypepair 2 0 0 0 0\n";
  out += "fix m8 all property/global pullOffForce peratomtypepair 2 0 0 0 0\n";
  out += "fix m9 all property/global surfaceEnergy peratomtypepair 2 0 0 0 0\n";
  out += "fix m10 all property/global coefficientPlasticityDepth peratomtypepair 2 0 0 0 0\n";
  out += "fix m11 all property/global adhesionExponent scalar 1.5\n";
  out += "fix m12 all property/global overlapExponent scalar 1.5\n";
  return out;
}

std::string checked_identifier(const std::string& text, const std::string& field) {
  static const std::regex allowed("^[A-Za-z0-9_.-]{1,64}$");
  if (!std::regex_match(text, allowed))
    throw ConfigError(fmt::format("field '{}': '{}' is not allowed in a LIGGGHTS deck (only letters, digits, '_', '.', "
                                  "'-', at most 64 characters)",
                                  field, text));
  return text;
}

std::string material_property_lines(const MaterialSet& m) {
  std::string out;
  out += fmt::format("fix m1 all property/global youngsModulus peratomtype {} {}\n", n(m.particle.youngs_modulus_pa()),
                     n(m.wall.youngs_modulus_pa()));
  out += fmt::format("fix m2 all property/global poissonsRatio peratomtype {} {}\n", n(m.particle.poisson_ratio),
                     n(m.wall.poisson_ratio));
  out += fmt::format("fix m3 all property/global coefficientRestitution peratomtypepair {}\n",
                     pair_matrix(m.particle_particle.restitution, m.particle_wall.restitution));
  out += fmt::format("fix m4 all property/global coefficientFriction peratomtypepair {}\n",
                     pair_matrix(m.particle_particle.static_friction, m.particle_wall.static_friction));
  out += fmt::format("fix m5 all property/global coefficientRollingFriction peratomtypepair {}\n",
                     pair_matrix(m.particle_particle.rolling_friction, m.particle_wall.rolling_friction));
  return out;
}

std::string elastic_contact_model() { return contact_model({}); }

std::string number(double value, const std::string& field) {
  if (!std::isfinite(value)) throw ConfigError(fmt::format("field '{}': {} is not a finite number", field, value));
  return fmt::format("{:.17g}", value);
}

std::string vtk_dump_commands(long every_steps) {
  // Coordination: touching neighbours (compute contact/atom counts pairs closer than r_i + r_j;
  // coord/gran is not compiled into the Debian build). Wall contacts are not counted, unlike
  // in the native frames' "coordination".
  std::string d = fmt::format("shell mkdir {}\n", kVtkDir);
  d += "compute coord all contact/atom\n";
  d += fmt::format("dump vtk all custom/vtk {} {}/particles_*.vtp id type x y z radius vx vy vz omegax omegay omegaz "
                   "fx fy fz c_coord\n",
                   every_steps, kVtkDir);
  return d;
}

namespace {

struct FillGeometry {
  bool clumps = false, by_mass = false;
  double r_max = 0;  // of a grain's bounding sphere (a clump's: alpha member radii)
  double insertion_radius = 0, insertion_bottom = 0, insertion_top = 0;
  double insertion_fraction = 0;
  double box_top() const { return insertion_top + 2 * r_max; }
};

FillGeometry fill_geometry(const Scenario& s) {
  FillGeometry g;
  const double radius = s.apparatus.diameter_m / 2;
  g.clumps = s.sizes.clumps();
  g.by_mass = s.sample_mass_kg > 0;
  if (g.clumps && !g.by_mass)
    throw ConfigError("clumps (particles.clump_aspect_ratio > 1) need the fill mass (sample_mass_kg): levelling the "
                      "bed would cut clumps apart");
  g.r_max = s.sizes.clump_aspect_ratio * s.sizes.member_radius_factor() * s.sizes.max_radius_m();
  // Insert enough solid for a dense random packing (solid fraction ~0.62) 15 % above the
  // fill height, so that levelling trims a full layer; or exactly the known fill mass.
  const double area = kPi * radius * radius;
  const double solid_volume = g.by_mass ? s.sample_mass_kg / s.fill_material.particle.density_kg_m3
                                        : 0.62 * area * s.apparatus.fill_height_m * 1.15;
  g.insertion_radius = radius - g.r_max;
  // Random sequential insertion stays well below ~0.38; clumps, whose bounding spheres hold
  // less solid, insert at 0.30 / alpha.
  g.insertion_fraction = 0.30 / s.sizes.clump_aspect_ratio;
  g.insertion_bottom = g.r_max;
  g.insertion_top = std::max(s.numerics.fill.insertion_height_m,
                             g.insertion_bottom + solid_volume / (g.insertion_fraction * kPi * g.insertion_radius *
                                                                  g.insertion_radius));
  return g;
}

// The grains' vertical velocity at insertion: downwards at the pour's release speed ("0.0" at rest).
std::string release_velocity_z(const FillSettings& fill) {
  const double speed = release_speed_m_s(fill);
  return speed > 0 ? n(-speed) : "0.0";
}

// The fill: insert, fall, settle; levelled to the fill height unless the fill mass is known.
// Clumps (3-sphere rigid bodies, fix multisphere) are inserted by mass only: levelling would
// cut bodies apart.
std::string fill_commands(const Scenario& s) {
  const FillGeometry g = fill_geometry(s);
  const bool clumps = g.clumps, by_mass = g.by_mass;
  const double dt = fill_timestep_s(s);

  std::string d = material_block(s.fill_material, dt);
  d += gravity_and_walls(s);
  const double member = s.sizes.member_radius_factor();
  for (std::size_t k = 0; k < s.sizes.radius_m.size(); ++k) {
    const std::uint64_t seed = prime_seed(s.packing_seed, static_cast<int>(k) + 1);
    if (clumps) {
      const double r = member * s.sizes.radius_m[k], c = (s.sizes.clump_aspect_ratio - 1) * r;
      d += fmt::format("fix pts{} all particletemplate/multisphere {} atom_type 1 density constant {} nspheres 3 "
                       "ntry 100000 spheres 0.0 0.0 {} {} 0.0 0.0 0.0 {} 0.0 0.0 {} {} type {}\n",
                       k, seed, n(s.fill_material.particle.density_kg_m3), n(-c), n(r), n(r), n(c), n(r), k + 1);
    } else {
      d += fmt::format("fix pts{} all particletemplate/sphere {} atom_type 1 density constant {} radius constant {}\n", k,
                       seed, n(s.fill_material.particle.density_kg_m3), n(s.sizes.radius_m[k]));
    }
  }
  d += fmt::format("fix pdd all particledistribution/discrete {} {}", prime_seed(s.packing_seed, 50), s.sizes.radius_m.size());
  for (std::size_t k = 0; k < s.sizes.radius_m.size(); ++k) d += fmt::format(" pts{} {}", k, n(s.sizes.mass_fraction[k]));
  d += "\n";
  d += fmt::format("region insreg cylinder z 0.0 0.0 {} {} {} units box\n", n(g.insertion_radius), n(g.insertion_bottom),
                   n(g.insertion_top));
  const std::string amount = by_mass ? fmt::format("mass_in_region {}", n(s.sample_mass_kg))
                                     : fmt::format("volumefraction_region {}", n(g.insertion_fraction));
  d += fmt::format(
      "fix ins all insert/pack seed {} distributiontemplate pdd maxattempt 2000 insert_every once overlapcheck yes "
      "all_in yes vel constant 0.0 0.0 {} region insreg {}\n",
      prime_seed(s.packing_seed, 60), release_velocity_z(s.numerics.fill), amount);
  // PUBLIC LIGGGHTS runs fix multisphere serially only (its shipped example says so).
  d += clumps ? "fix integr all multisphere\n" : "fix integr all nve/sphere\n";
  d += computes_block();
  d += "variable stage equal 0\n";
  d += "variable t equal step*dt\n";
  d += fmt::format("fix out all print {} \"${{t}} ${{natoms}} ${{ke}} ${{bt}}\" file fill_progress.txt screen no\n",
                   steps_for(0.01, dt));
  d += "run 1\n";
  d += "unfix ins\n";
  // Fall, then settle until the kinetic energy per grain drops below the threshold.
  const double fall_s = std::sqrt(2 * g.insertion_top / 9.81);
  d += fmt::format("run {}\n", steps_for(fall_s + s.numerics.fill.insertion_time_s, dt));
  const double ke_limit = s.numerics.fill.kinetic_energy_settled_j_per_particle;
  const long chunk = steps_for(0.01, dt);
  const long max_chunks = std::max(1L, std::lround(s.numerics.fill.settle_time_s / 0.01));
  d += fmt::format("variable kelim equal {}*atoms\n", n(ke_limit));
  d += run_until("settle1", chunk, max_chunks, "${ke} < ${kelim}");
  if (!by_mass) {
    d += fmt::format("region above block INF INF INF INF {} INF units box\n", n(s.apparatus.fill_height_m));
    d += "delete_atoms region above\n";
    d += run_until("settle2", chunk, max_chunks, "${ke} < ${kelim}");
  }
  return d;
}

}  // namespace

DeckFiles write_fill_deck(const Scenario& s) {
  if (s.sizes.clumps()) throw ConfigError("clump scenarios fill and compress in one deck (write_clump_deck)");
  std::string d = preamble(s, fill_geometry(s).box_top(), true);
  d += fill_commands(s);
  d += fmt::format("dump pk all custom 1 {} id type x y z radius mass\n", kPackingDump);
  d += "dump_modify pk format \"%d %d %.17g %.17g %.17g %.17g %.17g\"\n";
  d += "run 0\n";
  d += "undump pk\n";
  d += "print \"GRAINCAL_FILL_DONE\"\n";
  return {{kDeckName, d}};
}

namespace {

// Everything after the grains exist: the scenario's material, walls, piston, output, a short
// re-settle, then preload, load to the target force, and unload. piston_start is a number,
// or a deck variable for a bed whose top the deck itself computes.
std::string compression_commands(const Scenario& s, const std::string& piston_start, double bed_top_m, bool clumps) {
  const double dt = timestep_s(s);
  const double v_preload = s.protocol.preload_speed_m_s * s.numerics.preload_speedup;
  const double v_load = s.protocol.loading_speed_m_s * s.numerics.piston_speedup;
  const double v_unload = s.protocol.unloading_speed_m_s * s.numerics.piston_speedup;
  const long every = steps_for(s.numerics.output_interval_s, dt);
  // Check the force every ~10 um of piston travel: the branch is cut at the target later,
  // so the overshoot only has to be small against the stroke.
  const auto check_steps = [&](double speed) { return std::max(1L, std::lround(10e-6 / (speed * dt))); };
  const double max_stroke = 0.8 * bed_top_m;  // beyond this the target is unreachable: stop
  const auto max_checks = [&](double speed) {
    return std::max(1L, std::lround(max_stroke / (speed * dt * static_cast<double>(check_steps(speed)))));
  };

  std::string d;
  const ContactLaw law = compression_law(s);
  d += material_block(s.material, dt, law, kEepaReferenceOverlapRatio * s.sizes.mean_radius_m());
  if (clumps) {
    // The fill's walls and gravity stay: LIGGGHTS 3.8 cannot redefine a wall/gran fix, so
    // clumps take neither plastic nor cohesive contacts (docs/decisions/0004-liggghts-contact-laws-and-clumps.md).
    if (law.plasticity_ratio > 0) throw ConfigError("clumps with contact plasticity are not supported: LIGGGHTS cannot redefine the walls");
    if (law.cohesion_energy_density_j_m3 > 0) throw ConfigError("clumps with cohesion are not supported: LIGGGHTS cannot redefine the walls");
  } else {
    d += gravity_and_walls(s, law);
  }
  d += fmt::format("fix pmesh all mesh/surface/stress file piston.stl type 2 move 0.0 0.0 {}\n", piston_start);
  d += fmt::format("fix piston all wall/gran {} mesh n_meshes 1 meshes pmesh\n", contact_model(law));
  if (!clumps) {  // a clump deck keeps the fill's fix multisphere and diagnostics
    d += "fix integr all nve/sphere\n";
    d += computes_block();
  }
  d += "variable stage equal 1\n";
  d += "variable t equal step*dt\n";
  // The reference point starts at the origin of the mesh file and moves with the piston.
  d += fmt::format("variable zp equal {}+f_pmesh[9]\n", piston_start);
  d += "variable fp equal f_pmesh[3]\n";
  d += fmt::format(
      "fix out all print {} \"${{t}} ${{stage}} ${{zp}} ${{fp}} ${{fb}} ${{fwz}} ${{fwr}} ${{ke}} ${{bt}}\" "
      "file {} screen no title \"# time_s stage piston_z_m piston_force_n base_force_n wall_vertical_force_n "
      "wall_radial_force_n kinetic_energy_j bed_height_m\"\n",
      every, kSeriesFile);
  if (s.numerics.vtk_output) {
    d += vtk_dump_commands(steps_for(s.numerics.vtk_interval_s, dt));
  }
  // Re-settle briefly: the grains now carry the scenario's stiffness.
  d += "run 0\n";
  d += fmt::format("run {}\n", steps_for(kCompressionSettleTime_s, dt));
  const auto stage = [&](int stage_id, double velocity_z, const std::string& label, const std::string& condition,
                         double speed) {
    std::string out;
    out += fmt::format("variable stage equal {}\n", stage_id);
    out += fmt::format("fix pmove all move/mesh mesh pmesh linear 0.0 0.0 {}\n", n(velocity_z));
    out += "run 0\n";  // liggghts_inputs/README.md pitfall 9: a fresh move/mesh needs a set-up run
    out += run_until(label, check_steps(speed), max_checks(speed), condition);
    out += "unfix pmove\n";
    return out;
  };
  if (s.numerics.approach_speedup > 0) {
    const double v_approach = v_preload * s.numerics.approach_speedup;
    d += stage(2, -v_approach, "approach", "${fp} > 0", v_approach);
  }
  d += stage(2, -v_preload, "preload", fmt::format("${{fp}} >= {}", n(s.protocol.preload_force_n)), v_preload);
  d += fmt::format("if \"${{fp}} < {}\" then \"print 'GRAINCAL_ERROR preload force not reached'\" \"quit\"\n",
                   n(s.protocol.preload_force_n));
  d += stage(3, -v_load, "load", fmt::format("${{fp}} >= {}", n(s.protocol.target_force_n)), v_load);
  d += fmt::format("if \"${{fp}} < {}\" then \"print 'GRAINCAL_ERROR target force not reached'\" \"quit\"\n",
                   n(s.protocol.target_force_n));
  if (clumps) {  // mol: the body of each member sphere, so that its own members are no contacts
    d += fmt::format("dump peak all custom 1 {} id type mol x y z radius mass\n", kPeakDump);
    d += "dump_modify peak format \"%d %d %d %.17g %.17g %.17g %.17g %.17g\"\n";
  } else {
    d += fmt::format("dump peak all custom 1 {} id type x y z radius mass\n", kPeakDump);
    d += "dump_modify peak format \"%d %d %.17g %.17g %.17g %.17g %.17g\"\n";
  }
  d += "run 0\n";
  d += "undump peak\n";
  d += fmt::format("print \"GRAINCAL_PEAK_PISTON_Z ${{zp}}\"\n");
  d += stage(4, v_unload, "unload", fmt::format("${{fp}} <= {}", n(s.protocol.end_force_n)), v_unload);
  d += "print \"GRAINCAL_COMPRESSION_DONE\"\n";
  return d;
}

}  // namespace

DeckFiles write_compression_deck(const Scenario& s, const Packing& packing) {
  const double radius = s.apparatus.diameter_m / 2;
  const double bed_top = packing.top_m();
  const double piston_start = bed_top + 0.5 * s.sizes.min_radius_m() + kPerturbationStep_m * s.perturbation;
  const double box_top = std::max(piston_start, s.apparatus.height_m) + 4 * s.sizes.max_radius_m();
  const double half = radius + 2 * s.sizes.max_radius_m();

  std::string data = "graincal packing (generated)\n\n";
  data += fmt::format("{} atoms\n2 atom types\n\n", packing.spheres.size());
  data += fmt::format("{} {} xlo xhi\n{} {} ylo yhi\n{} {} zlo zhi\n\nAtoms\n\n", n(-half), n(half), n(-half), n(half),
                      n(-2 * s.sizes.max_radius_m()), n(box_top));
  for (std::size_t k = 0; k < packing.spheres.size(); ++k) {
    const auto& p = packing.spheres[k];
    // atom_style granular: id type diameter density x y z. The grain density is the
    // scenario's, so that a fill with another material's density is not carried over.
    data += fmt::format("{} 1 {} {} {} {} {}\n", k + 1, n(2 * p.radius_m), n(s.material.particle.density_kg_m3),
                        n(p.x_m), n(p.y_m), n(p.z_m));
  }

  std::string d = preamble(s, box_top, false);
  d += compression_commands(s, n(piston_start), bed_top, false);
  return {{kDeckName, d}, {"packing.data", data}, {"piston.stl", piston_stl(0.998 * radius)}};
}

DeckFiles write_clump_deck(const Scenario& s) {
  if (!s.sizes.clumps()) throw ConfigError("write_clump_deck: the scenario has spheres (clump_aspect_ratio 1)");
  const FillGeometry g = fill_geometry(s);
  const double box_top = std::max(g.box_top(), s.apparatus.height_m + 4 * g.r_max);
  std::string d = preamble(s, box_top, true);
  d += fill_commands(s);
  // The settled packing with each member's body (mol), for the native kernel to compress the
  // same bodies (verify/oedometer_crosscheck.cpp).
  d += fmt::format("dump pk all custom 1 {} id type mol x y z radius mass\n", kPackingDump);
  d += "dump_modify pk format \"%d %d %d %.17g %.17g %.17g %.17g %.17g\"\n";
  d += "run 0\n";
  d += "undump pk\n";
  // The compression decks of spheres re-read the packing; here the bodies stay in memory.
  // The piston starts half a smallest member radius above the settled bed, as there.
  d += "unfix out\n";
  d += fmt::format("variable pstart equal ${{bt}}+{}\n",
                   n(0.5 * s.sizes.min_contact_radius_m() + kPerturbationStep_m * s.perturbation));
  d += "print \"GRAINCAL_BED_TOP ${bt}\"\n";
  d += compression_commands(s, "${pstart}", s.apparatus.height_m, true);
  return {{kDeckName, d}, {"piston.stl", piston_stl(0.998 * s.apparatus.diameter_m / 2)}};
}

}  // namespace graincal::liggghts
