#include "liggghts/chamber_deck.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.hpp"

namespace graincal::liggghts {
namespace {

std::string n(double value) { return number(value, "value"); }
long steps_for(double seconds, double dt) { return std::max(1L, std::lround(seconds / dt)); }

// The lid: a rectangle of two facets in the plane z = 0, facing down.
std::string lid_stl(double hw, double ht) {
  const auto v = [&](double x, double y) { return fmt::format("   vertex {} {} 0\n", n(x), n(y)); };
  const auto facet = [&](const std::string& a, const std::string& b, const std::string& c) {
    return fmt::format(" facet normal 0 0 -1\n  outer loop\n{}{}{}  endloop\n endfacet\n", a, b, c);
  };
  return "solid lid\n" + facet(v(-hw, -ht), v(hw, ht), v(hw, -ht)) + facet(v(-hw, -ht), v(-hw, ht), v(hw, ht)) +
         "endsolid lid\n";
}

}  // namespace

DeckFiles write_chamber_deck(const ChamberTest& t) {
  const CuboidChamber& c = t.chamber;
  const SizeDistribution& sd = t.sizes;
  if (sd.radius_m.empty() || sd.clumps()) throw ConfigError("chamber deck: the grains are spheres of at least one size");
  const double hw = 0.5 * c.width_m, ht = 0.5 * c.thickness_m, r_max = sd.max_radius_m(), r_min = sd.min_radius_m();
  const double dt = chamber_timestep_s(t);
  const ChamberPour pour = chamber_pour(t);
  const double pour_width = pour.width_m, insertion_top = pour.column_top_m;
  const double box_top = insertion_top + 4 * r_max;
  const std::string model = elastic_contact_model();

  std::string d = "# graincal cuboid chamber deck (generated; do not edit)\n";
  d += "atom_style granular\natom_modify map array sort 0 0\nboundary f f f\nnewton off\ncommunicate single vel yes\n";
  d += "units si\nprocessors * * 1\n";  // liggghts_inputs/README.md pitfall 11: never split the tall axis
  d += fmt::format("region domain block {} {} {} {} {} {} units box\ncreate_box 2 domain\n", n(-hw - 2 * r_max),
                   n(hw + 2 * r_max), n(-ht - 2 * r_max), n(ht + 2 * r_max), n(-2 * r_max), n(box_top));
  d += fmt::format("neighbor {} bin\nneigh_modify delay 0\nhard_particles yes\n", n(0.25 * r_min));
  d += material_property_lines(t.material);
  d += fmt::format("pair_style gran {}\npair_coeff * *\ntimestep {}\n", model, n(dt));
  d += "fix gravi all gravity 9.81 vector 0.0 0.0 -1.0\n";
  d += fmt::format("fix base all wall/gran {} primitive type 2 zplane 0.0 store_force yes\n", model);
  d += fmt::format("fix xlo all wall/gran {} primitive type 2 xplane {} store_force yes\n", model, n(-hw));
  d += fmt::format("fix xhi all wall/gran {} primitive type 2 xplane {} store_force yes\n", model, n(hw));
  // The walls of normal y stand wall_floor_gap_m above the floor, below every grain's centre
  // (the job reader refuses a gap of a radius or more): a plane to the floor touches the grains
  // where they would, and LIGGGHTS takes one mesh wall fix only (the lid's).
  d += fmt::format("fix ylo all wall/gran {} primitive type 2 yplane {} store_force yes\n", model, n(-ht));
  d += fmt::format("fix yhi all wall/gran {} primitive type 2 yplane {} store_force yes\n", model, n(ht));

  // The pour: random non-overlapping grains over the pour's part of the width, released at rest.
  for (std::size_t k = 0; k < sd.radius_m.size(); ++k)
    d += fmt::format("fix pts{} all particletemplate/sphere {} atom_type 1 density constant {} radius constant {}\n", k,
                     prime_seed(t.packing_seed, 100 + static_cast<int>(k)), n(t.material.particle.density_kg_m3), n(sd.radius_m[k]));
  d += fmt::format("fix pdd all particledistribution/discrete {} {}", prime_seed(t.packing_seed, 150), sd.radius_m.size());
  for (std::size_t k = 0; k < sd.radius_m.size(); ++k) d += fmt::format(" pts{} {}", k, n(sd.mass_fraction[k]));
  d += "\n";
  d += fmt::format("region insreg block {} {} {} {} 0.0 {} units box\n", n(-hw), n(-hw + pour_width), n(-ht), n(ht), n(insertion_top));
  d += fmt::format(
      "fix ins all insert/pack seed {} distributiontemplate pdd maxattempt 5000 insert_every once overlapcheck yes all_in yes "
      "vel constant 0.0 0.0 0.0 region insreg volumefraction_region {}\n",
      prime_seed(t.packing_seed, 160), n(t.numerics.insertion_volume_fraction));
  d += "fix integr all nve/sphere\n";
  d += "compute rad all property/atom radius\n";  // liggghts_inputs/README.md pitfall 3
  d += "variable ztop atom z+c_rad\ncompute bedtop all reduce max v_ztop\nvariable bt equal c_bedtop\n";
  d += "variable vol atom 4.0/3.0*PI*c_rad*c_rad*c_rad\ncompute solid all reduce sum v_vol\nvariable solid equal c_solid\n";
  d += "variable ke equal ke\nvariable natoms equal atoms\nvariable massall equal mass(all)\n";
  // The thermo line at the end of every run keeps the computes current for the prints between runs.
  d += "thermo_style custom step atoms ke c_bedtop c_solid\nthermo 100000\nthermo_modify lost error norm no\n";
  d += "run 1\nunfix ins\n";
  const double fall_s = std::sqrt(2 * insertion_top / 9.81);
  d += fmt::format("run {}\n", steps_for(fall_s, dt));
  const long chunk = steps_for(0.01, dt);
  const long max_chunks = std::max(1L, std::lround(t.numerics.settle_time_s / 0.01));
  d += fmt::format("variable kelim equal {}*atoms\n", n(t.numerics.kinetic_energy_settled_j_per_particle));
  d += run_until("settle1", chunk, max_chunks, "${ke} < ${kelim}");
  d += fmt::format("region above block INF INF INF INF {} INF units box\ndelete_atoms region above\n", n(c.fill_height_m));
  d += run_until("settle2", chunk, max_chunks, "${ke} < ${kelim}");
  d += "run 0\nprint \"GRAINCAL_CHAMBER_FILL ${natoms} ${massall} ${solid}\"\n";

  // The lid: a mesh 0.2 % smaller than the box, 5 % of the smallest radius above the top grain.
  d += fmt::format("variable lstart equal ${{bt}}+{}\n", n(0.05 * r_min));
  d += "fix mlid all mesh/surface/stress file lid.stl type 2 move 0.0 0.0 ${lstart}\n";
  d += fmt::format("fix lidwall all wall/gran {} mesh n_meshes 1 meshes mlid\n", model);
  d += "compute fbase all reduce sum f_force_base[3]\n";
  d += "variable fzwall atom f_force_xlo[3]+f_force_xhi[3]+f_force_ylo[3]+f_force_yhi[3]\n";
  d += "compute fxlo all reduce sum f_force_xlo[1]\ncompute fxhi all reduce sum f_force_xhi[1]\n";
  d += "compute fylo all reduce sum f_force_ylo[2]\ncompute fyhi all reduce sum f_force_yhi[2]\n";
  d += "compute fzx all reduce sum v_fzwall\n";
  // Forces on the walls: the primitives store the force on each grain, the lid's mesh the force on it.
  d += "variable t equal step*dt\nvariable stage equal 1\n";
  d += "variable zl equal ${lstart}+f_mlid[9]\nvariable fl equal f_mlid[3]\nvariable fb equal c_fbase\n";
  d += "variable fx0 equal c_fxlo\nvariable fx1 equal -c_fxhi\nvariable fy0 equal c_fylo\nvariable fy1 equal -c_fyhi\n";
  d += "variable fwz equal c_fzx\n";
  d += fmt::format(
      "fix out all print {} \"${{t}} ${{stage}} ${{zl}} ${{fl}} ${{fb}} ${{fx0}} ${{fx1}} ${{fy0}} ${{fy1}} ${{fwz}} ${{ke}}\" file {} "
      "screen no title \"# time_s stage lid_z_m lid_force_n base_force_n wall_x_minus_n wall_x_plus_n wall_y_minus_n "
      "wall_y_plus_n wall_vertical_force_n kinetic_energy_j\"\n",
      steps_for(t.numerics.output_interval_s, dt), kChamberSeriesFile);
  d += "run 0\n";
  const double speed = t.protocol.lid_speed_m_s * t.numerics.lid_speedup;
  const double area = c.width_m * c.thickness_m;
  // The force is checked every 2 um of lid travel: the overshoot of the target stays small
  // against a stroke of about 1 mm.
  const long check = std::max(1L, std::lround(2e-6 / (speed * dt)));
  const long max_checks = std::max(1L, std::lround(0.5 * c.fill_height_m / (speed * dt * static_cast<double>(check))));
  const auto stage = [&](int id, double velocity, const std::string& label, const std::string& condition) {
    return fmt::format("variable stage equal {}\nfix lmove all move/mesh mesh mlid linear 0.0 0.0 {}\nrun 0\n", id, n(velocity)) +
           run_until(label, check, max_checks, condition) + "unfix lmove\n";
  };
  d += stage(1, -speed, "approach", "${fl} > 0");
  d += stage(3, -speed, "load", fmt::format("${{fl}} >= {}", n(t.protocol.target_pressure_pa * area)));
  d += fmt::format("if \"${{fl}} < {}\" then \"print 'GRAINCAL_ERROR target pressure not reached'\" \"quit\"\n",
                   n(t.protocol.target_pressure_pa * area));
  d += stage(4, speed, "unload", fmt::format("${{fl}} <= {}", n(t.protocol.end_pressure_pa * area)));
  d += "print \"GRAINCAL_CHAMBER_DONE\"\n";
  return {{kDeckName, d}, {"lid.stl", lid_stl(0.998 * hw, 0.998 * ht)}};
}

}  // namespace graincal::liggghts
