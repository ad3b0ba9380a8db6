#include "liggghts/dryer_deck.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.hpp"

namespace graincal::liggghts {
namespace {

std::string n(double value) { return number(value, "value"); }

// One baffle: a rectangle across the slab from its root on the steel wall to its tip, two
// facets.
std::string baffles_stl(const DryerChannel& c) {
  const auto vertex = [](double x, double y, double z) { return fmt::format("   vertex {} {} {}\n", n(x), n(y), n(z)); };
  const auto facet = [](const std::string& a, const std::string& b, const std::string& v) {
    return fmt::format(" facet normal 0 0 0\n  outer loop\n{}{}{}  endloop\n endfacet\n", a, b, v);
  };
  std::string out = "solid baffles\n";
  const double x1 = c.baffle_tip_x_m(), d = c.depth_m;
  for (std::size_t k = 0; k < c.baffle_count; ++k) {
    const double z0 = c.baffle_root_z_m(k), z1 = c.baffle_tip_z_m(k);
    out += facet(vertex(0, 0, z0), vertex(0, d, z0), vertex(x1, d, z1));
    out += facet(vertex(0, 0, z0), vertex(x1, d, z1), vertex(x1, 0, z1));
  }
  return out + "endsolid baffles\n";
}

// A 3 x 3 per-type-pair matrix: 1 grain, 2 steel (wall and baffles), 3 frictionless walls.
std::string pair_matrix(double grain_grain, double grain_steel, double grain_smooth) {
  return fmt::format("3 {0} {1} {2} {1} {1} {2} {2} {2} {2}", n(grain_grain), n(grain_steel), n(grain_smooth));
}

}  // namespace

DryerDeckSteps dryer_deck_steps(const DryerTest& t) {
  const double dt = dryer_timestep_s(t);
  DryerDeckSteps s;
  s.pour = std::max(1L, static_cast<long>(std::ceil(t.flow.settle_s / dt)));
  s.insertion = std::max(1L, std::lround(0.6 * t.flow.settle_s / dt));
  s.insert_every = std::max(1L, std::lround(0.02 / dt));
  s.sample_every = std::max(1L, std::lround(t.flow.sample_interval_s / dt));
  s.warm_up = static_cast<long>(std::ceil(t.flow.warm_up_s / dt));
  s.warm_up += (s.sample_every - (s.pour + s.warm_up) % s.sample_every) % s.sample_every;
  s.samples = std::max(1L, std::lround(t.flow.measure_s / (static_cast<double>(s.sample_every) * dt)));
  s.frame_every = s.sample_every * std::max(1L, s.samples / 10);
  return s;
}

DeckFiles write_dryer_deck(const DryerTest& t) {
  if (const auto problem = find_dryer_problem(t))
    throw ConfigError(fmt::format("dryer channel: [{}] {}: {}", problem->section, problem->field, problem->message));
  const DryerChannel& c = t.channel;
  const double r = t.grain.member_radius_m, offset = (t.grain.clump_aspect_ratio - 1) * r;
  const double height = c.height_m(), dt = dryer_timestep_s(t);
  const DryerDeckSteps steps = dryer_deck_steps(t);
  const ElasticMaterial grain = dryer_flow_particle(t), &steel = t.material.wall;
  const PairProperties &pp = t.material.particle_particle, &pw = t.material.particle_wall;
  const std::string model = elastic_contact_model();

  std::string d = "# graincal dryer channel deck (generated; do not edit)\n";
  d += "atom_style granular\natom_modify map array sort 0 0\nboundary f f p\nnewton off\ncommunicate single vel yes\n";
  d += "units si\n";
  // The fixed faces stand two radii outside the walls (a grain never reaches them); z is the period.
  d += fmt::format("region domain block {} {} {} {} 0.0 {} units box\ncreate_box 3 domain\n", n(-2 * r), n(c.width_m + 2 * r),
                   n(-2 * r), n(c.depth_m + 2 * r), n(height));
  d += fmt::format("neighbor {} bin\nneigh_modify delay 0\nhard_particles yes\n", n(0.4 * r));
  d += fmt::format("fix m1 all property/global youngsModulus peratomtype {} {} {}\n", n(grain.youngs_modulus_pa()),
                   n(steel.youngs_modulus_pa()), n(steel.youngs_modulus_pa()));
  d += fmt::format("fix m2 all property/global poissonsRatio peratomtype {} {} {}\n", n(grain.poisson_ratio),
                   n(steel.poisson_ratio), n(steel.poisson_ratio));
  d += fmt::format("fix m3 all property/global coefficientRestitution peratomtypepair {}\n",
                   pair_matrix(pp.restitution, pw.restitution, pw.restitution));
  d += fmt::format("fix m4 all property/global coefficientFriction peratomtypepair {}\n",
                   pair_matrix(t.particle_friction, t.grain_wall_friction, 0));
  d += fmt::format("fix m5 all property/global coefficientRollingFriction peratomtypepair {}\n",
                   pair_matrix(pp.rolling_friction, pw.rolling_friction, 0));
  d += fmt::format("pair_style gran {}\npair_coeff * *\ntimestep {}\n", model, n(dt));
  d += fmt::format("fix gravi all gravity {} vector 0.0 0.0 -1.0\n", n(kDryerGravity_m_s2));
  d += fmt::format("fix steel all wall/gran {} primitive type 2 xplane 0.0 store_force yes\n", model);
  d += fmt::format("fix sym all wall/gran {} primitive type 3 xplane {} store_force yes\n", model, n(c.width_m));
  d += fmt::format("fix ylo all wall/gran {} primitive type 3 yplane 0.0 store_force yes\n", model);
  d += fmt::format("fix yhi all wall/gran {} primitive type 3 yplane {} store_force yes\n", model, n(c.depth_m));
  d += fmt::format("fix floor all wall/gran {} primitive type 2 zplane 0.0\n", model);
  d += fmt::format("fix baf all mesh/surface/stress file {} type 2\n", kDryerBafflesMesh);
  d += fmt::format("fix bafwall all wall/gran {} mesh n_meshes 1 meshes baf\n", model);

  // The pour (see the header): three spheres in a row along the template's x.
  d += fmt::format("fix pts all particletemplate/multisphere {} atom_type 1 density constant {} nspheres 3 ntry 100000 "
                   "spheres {} 0.0 0.0 {} 0.0 0.0 0.0 {} {} 0.0 0.0 {} type 1\n",
                   prime_seed(t.packing_seed, 1), n(t.material.particle.density_kg_m3), n(-offset), n(r), n(r), n(offset), n(r));
  d += fmt::format("fix pdd all particledistribution/discrete {} 1 pts 1.0\n", prime_seed(t.packing_seed, 50));
  d += fmt::format("region whole block 0.0 {} 0.0 {} 0.0 {} units box\n", n(c.width_m), n(c.depth_m), n(height - 2 * r));
  std::string regions = "whole";
  for (std::size_t k = 0; k < c.baffle_count; ++k) {
    d += fmt::format("region nb{} block INF {} INF INF {} {} side out units box\n", k, n(c.baffle_tip_x_m() + 0.1 * r),
                     n(c.baffle_tip_z_m(k) - 0.1 * r), n(c.baffle_root_z_m(k) + 0.1 * r));
    regions += fmt::format(" nb{}", k);
  }
  d += fmt::format("region free intersect {} {} units box\n", c.baffle_count + 1, regions);
  const auto target =
      std::lround(t.flow.fill_solid_fraction * c.width_m * c.depth_m * height / t.grain.volume_m3());
  d += fmt::format(
      "fix ins all insert/pack seed {} distributiontemplate pdd maxattempt 2000 insert_every {} overlapcheck yes all_in yes "
      "orientation random vel constant 0.0 0.0 0.0 region free particles_in_region {}\n",
      prime_seed(t.packing_seed, 60), steps.insert_every, target);
  d += "fix integr all multisphere\n";
  // Defined before the first run, as LIGGGHTS requires; evaluated only at the samples.
  d += "compute pairs all pair/gran/local delta\ncompute overlap all reduce max c_pairs[1]\n";
  d += "variable natoms equal atoms\nvariable t equal step*dt\n";
  d += fmt::format("fix progress all print {} \"${{t}}\" file {} screen no\n", steps.sample_every * 10, kDryerProgressFile);
  d += fmt::format("thermo_style custom step atoms ke\nthermo {}\nthermo_modify lost error norm no\n", steps.sample_every * 10);
  d += fmt::format("run {}\nunfix ins\n", steps.insertion);
  d += fmt::format("run {}\nunfix floor\n", std::max(1L, steps.pour - steps.insertion));
  d += "print \"GRAINCAL_DRYER_GRAINS ${natoms}\"\n";
  if (steps.warm_up > 0) d += fmt::format("run {}\n", steps.warm_up);

  // The window.
  d += fmt::format("write_dump all custom {} id mol x y z\n", kDryerMembersDump);
  d += "variable middle atom (id%3)==2\n";
  d += fmt::format("dump flow all custom {} {} id mol x y z vx vy vz iz mass\ndump_modify flow thresh v_middle == 1\n",
                   steps.sample_every, kDryerFlowDump);
  d += "compute fsteel all reduce sum f_force_steel[3]\n";
  d += "variable fzsmooth atom f_force_sym[3]+f_force_ylo[3]+f_force_yhi[3]\ncompute fsmooth all reduce sum v_fzsmooth\n";
  d += "variable fbaffles equal -f_baf[3]\n";  // the mesh's force is the grains' on it
  d += fmt::format("fix forces all ave/time 1 {0} {0} c_fsteel c_fsmooth v_fbaffles file {1}\n", steps.sample_every, kDryerForcesFile);
  d += fmt::format("fix overlaps all ave/time {0} 1 {0} c_overlap file {1}\n", steps.sample_every, kDryerOverlapFile);
  d += vtk_dump_commands(steps.frame_every);
  // One interval more than the window: the window starts at the second sample (liggghts/dryer_output.hpp).
  d += fmt::format("run {}\n", steps.sample_every * (steps.samples + 1));
  d += "print \"GRAINCAL_DRYER_DONE\"\n";
  return {{kDeckName, d}, {kDryerBafflesMesh, baffles_stl(c)}};
}

}  // namespace graincal::liggghts
