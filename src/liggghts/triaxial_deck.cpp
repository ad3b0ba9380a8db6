#include "liggghts/triaxial_deck.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/pair_coefficients.hpp"

namespace graincal::liggghts {
namespace {

std::string n(double value) { return number(value, "triaxial"); }

struct Wall {
  int axis;     // 0 x, 1 y, 2 z
  double sign;  // the inward normal along the axis
};
constexpr std::array<Wall, 6> kWalls = {{{0, 1}, {0, -1}, {1, 1}, {1, -1}, {2, 1}, {2, -1}}};

// One facet in the plane normal to the wall's axis through `centre`, its normal into the
// specimen, covering the square of half-width `half` around the centre: a wall of two facets
// has an edge across the face, and grains on it met LIGGGHTS' edge contacts (docs/decisions/0017).
std::string wall_stl(const Wall& w, std::array<double, 3> centre, double half) {
  const int u = (w.axis + 1) % 3, v = (w.axis + 2) % 3;
  const auto corner = [&](double su, double sv) {
    std::array<double, 3> c = centre;
    c[u] += su * half;
    c[v] += sv * half;
    return fmt::format("   vertex {} {} {}\n", n(c[0]), n(c[1]), n(c[2]));
  };
  std::array<double, 3> normal{0, 0, 0};
  normal[w.axis] = w.sign;
  // (-1, -1), (3, -1), (-1, 3): its long side passes through the square's corner (1, 1).
  const std::string a = corner(-1, -1), b = corner(3, -1), c = corner(-1, 3);
  return fmt::format("solid wall\n facet normal {} {} {}\n  outer loop\n", normal[0], normal[1], normal[2]) +
         (w.sign > 0 ? a + b + c : a + c + b) + "  endloop\n endfacet\nendsolid wall\n";
}

// max(a, b) as LIGGGHTS variables write it (liggghts_inputs/README.md pitfall 7).
std::string max_of(const std::vector<std::string>& terms) {
  std::string out = terms.front();
  for (std::size_t k = 1; k < terms.size(); ++k) out = fmt::format("(({0})+({1})+abs(({0})-({1})))/2", out, terms[k]);
  return out;
}

}  // namespace

TriaxialDeckSteps triaxial_deck_steps(const TriaxialTest& t, const TriaxialPacking& start) {
  (void)start;
  TriaxialDeckSteps s;
  s.max_checks = 20'000'000 / s.check_every;
  const double dt = triaxial_timestep_s(t);
  // The native run's loading: the top wall's travel to loading_strain of the height at the
  // isotropic state, which the deck cannot know in advance; the height of the start bounds it
  // (compaction only shortens it), so the deck runs the steps of that height and the reader
  // stops the series at loading_strain.
  const double travel = t.protocol.loading_strain * contact_strain_scale(t) * start.side_m;
  s.loading = std::max(1L, std::lround(travel / (loading_speed_m_s(t) * dt)));
  s.sample_every = std::max(1L, s.loading / 400);
  return s;
}

DeckFiles write_triaxial_deck(const TriaxialTest& t, const TriaxialPacking& start) {
  if (start.spheres.empty() || !(start.side_m > 0)) throw ConfigError("triaxial deck: the start holds no grains");
  const TriaxialSpecimen& sp = t.specimen;
  const double side = start.side_m, p = t.protocol.confining_pressure_pa;
  const double r = sp.mean_radius_m, r_min = r * (1 - sp.radius_spread), m_mean = mean_grain_mass_kg(t);
  const double kn = t.contact.normal_stiffness_n_per_m, kt = t.contact.tangential_stiffness_n_per_m();
  // The native run's contacts (native/triaxial.cpp): grains with their friction at m* of two
  // mean grains, frictionless walls at m* of one.
  const PairCoefficients grains = linear_pair({kn, kt, t.contact.restitution, t.contact.friction, 0.5 * m_mean});
  const PairCoefficients walls = linear_pair({kn, kt, t.contact.restitution, 0.0, m_mean});
  const double top = servo_top_speed_m_s(t), load = loading_speed_m_s(t), vel_max = std::max(top, load);
  const TriaxialDeckSteps steps = triaxial_deck_steps(t, start);
  DeckFiles files;

  // The walls cover 0.75 of the side from the centre, past every face they meet (the faces
  // only shrink while the walls close in), and reach 2.25 sides out; the box holds them
  // (liggghts_inputs/README.md pitfall 10).
  const std::array<double, 3> centre{0, 0, 0.5 * side};
  std::string data = "graincal triaxial start (generated; do not edit)\n\n";
  data += fmt::format("{} atoms\n2 atom types\n\n", start.spheres.size());
  data += fmt::format("{} {} xlo xhi\n{} {} ylo yhi\n{} {} zlo zhi\n\nAtoms\n\n", n(-2.5 * side), n(2.5 * side), n(-2.5 * side),
                      n(2.5 * side), n(-2 * side), n(3 * side));
  for (std::size_t i = 0; i < start.spheres.size(); ++i) {
    const Sphere& s = start.spheres[i];
    // atom_style granular: id type diameter density x y z
    data += fmt::format("{} 1 {} {} {} {} {}\n", i + 1, n(2 * s.radius_m), n(s.density_kg_m3 > 0 ? s.density_kg_m3 : sp.density_kg_m3),
                        n(s.x_m), n(s.y_m), n(s.z_m));
  }
  files[kTriaxialDataFile] = data;
  for (std::size_t k = 0; k < kWalls.size(); ++k) {
    std::array<double, 3> c = centre;
    c[kWalls[k].axis] -= kWalls[k].sign * 0.5 * side;
    files["wall_" + kTriaxialWalls[k] + ".stl"] = wall_stl(kWalls[k], c, 0.75 * side);
  }

  const auto pair = [](double grain_grain, double grain_wall) {
    return fmt::format("2 {} {} {} {}", n(grain_grain), n(grain_wall), n(grain_wall), n(grain_wall));
  };
  std::string d = "# graincal triaxial deck (generated; do not edit)\n";
  d += "atom_style granular\natom_modify map array sort 0 0\nboundary f f f\nnewton off\n";
  d += "communicate single vel yes\nunits si\n";
  d += fmt::format("read_data {}\n", kTriaxialDataFile);
  d += fmt::format("neighbor {} bin\nneigh_modify delay 0\n", n(0.4 * r_min));
  d += "hard_particles yes\n";
  // hooke/stiffness takes k_n, k_t and the damping per unit m* (absolute_damping off) per type
  // pair (1 grain, 2 wall); LIGGGHTS still asks every type for the elastic constants, which it
  // does not use here.
  d += "fix m1 all property/global youngsModulus peratomtype 1e7 1e7\n";
  d += "fix m2 all property/global poissonsRatio peratomtype 0.3 0.3\n";
  d += fmt::format("fix m3 all property/global coefficientFriction peratomtypepair {}\n", pair(grains.friction, 0));
  d += fmt::format("fix k1 all property/global kn peratomtypepair {}\n", pair(kn, kn));
  d += fmt::format("fix k2 all property/global kt peratomtypepair {}\n", pair(kt, kt));
  d += fmt::format("fix k3 all property/global gamman peratomtypepair {}\n",
                   pair(grains.linear_normal_damping_per_s, walls.linear_normal_damping_per_s));
  d += fmt::format("fix k4 all property/global gammat peratomtypepair {}\n",
                   pair(grains.linear_tangential_damping_per_s, walls.linear_tangential_damping_per_s));
  d += "pair_style gran model hooke/stiffness tangential history\npair_coeff * *\n";
  d += fmt::format("timestep {}\n", n(triaxial_timestep_s(t)));
  d += fmt::format("variable p equal {}\n", n(p));
  // Each wall's force target: the pressure on its face's current area (the other walls'
  // positions, f_w*[7..9] being the walls' reference points).
  const std::array<std::string, 3> target = {"v_fx", "v_fy", "v_fz"};
  std::string mesh_list;
  for (std::size_t k = 0; k < kWalls.size(); ++k) {
    const Wall& w = kWalls[k];
    std::array<double, 3> c = centre;
    c[w.axis] -= w.sign * 0.5 * side;
    std::array<double, 3> axis{0, 0, 0};
    axis[w.axis] = w.sign;
    d += fmt::format(
        "fix w{0} all mesh/surface/stress/servo file wall_{0}.stl type 2 com {1} {2} {3} ctrlPV force axis {4} {5} {6} "
        "target_val {7} vel_max {8} kp {9} ki 0 kd 0\n",
        kTriaxialWalls[k], n(c[0]), n(c[1]), n(c[2]), axis[0], axis[1], axis[2], target[w.axis], n(vel_max),
        n(top / vel_max / t.numerics.servo_band));
    mesh_list += " w" + kTriaxialWalls[k];
  }
  d += fmt::format("fix walls all wall/gran model hooke/stiffness tangential history mesh n_meshes 6 meshes{}\n", mesh_list);
  d += "fix integr all nve/sphere\n";
  d += "variable lx equal f_wxhi[7]-f_wxlo[7]\nvariable ly equal f_wyhi[8]-f_wylo[8]\nvariable lz equal f_wzhi[9]-f_wzlo[9]\n";
  d += "variable fx equal v_p*v_ly*v_lz\nvariable fy equal v_p*v_lx*v_lz\nvariable fz equal v_p*v_lx*v_ly\n";
  // The walls' forces are the grains' on them (outwards): compression positive on each face.
  const std::array<std::string, 3> area = {"(v_ly*v_lz)", "(v_lx*v_lz)", "(v_lx*v_ly)"};
  std::vector<std::string> errors;
  for (std::size_t k = 0; k < kWalls.size(); ++k) {
    const Wall& w = kWalls[k];
    d += fmt::format("variable s{0} equal {1}f_w{0}[{2}]/{3}\n", kTriaxialWalls[k], w.sign > 0 ? "-" : "", w.axis + 1, area[w.axis]);
    errors.push_back(fmt::format("abs(v_s{}-v_p)", kTriaxialWalls[k]));
  }
  d += fmt::format("variable worst equal ({})/v_p\n", max_of(errors));
  d += "variable fm atom sqrt(fx*fx+fy*fy+fz*fz)\ncompute fsum all reduce sum v_fm\n";
  d += fmt::format("variable unb equal c_fsum/atoms/(v_p*{})\n", n(4 * r * r));
  d += "compute cn all contact/atom\ncompute ncon all reduce sum c_cn\nvariable contacts equal c_ncon/2\n";
  // Defined before the first run, as the dryer deck found pair/gran/local needs.
  d += "compute pairs all pair/gran/local delta\ncompute overlap all reduce max c_pairs[1]\n";
  d += "variable step equal step\n";
  // ParaView frames of the isotropic state and the end of the loading, as the native run's.
  d += fmt::format("shell mkdir {}\n", kVtkDir);
  const std::string frame = fmt::format(
      "write_dump all custom/vtk {}/particles_${{step}}.vtp id type x y z radius vx vy vz fx fy fz c_cn\n", kVtkDir);
  std::string row = "${step} ${lx} ${ly} ${lz}";
  for (const std::string& w : kTriaxialWalls) row += " ${s" + w + "}";
  row += " ${contacts} ${unb} ${ovl}";
  d += "variable ovl equal c_overlap\n";
  // Every compute a check or a row reads between runs is in the thermo line, which LIGGGHTS
  // evaluates at the last step of every run (a variable may not call a compute between runs).
  d += "thermo_style custom step atoms ke v_worst v_unb v_contacts v_ovl\nthermo 20000\nthermo_modify lost error norm no\n";
  // The series prints from the start (a fix defined later would need a run set-up, which
  // clears the contacts' tangential history); the reader keeps the rows after the isotropic state.
  d += fmt::format("fix series all print {} \"{}\" file {} screen no title none\n", steps.sample_every, row, kTriaxialSeriesFile);
  d += "run 0\n";
  d += run_until("iso", steps.check_every, steps.max_checks,
                 fmt::format("${{worst}} < {} && ${{unb}} < {}", n(t.numerics.stress_tolerance), n(t.numerics.unbalanced_force_tolerance)));
  d += fmt::format(
      "if \"${{worst}} >= {} || ${{unb}} >= {}\" then \"print 'GRAINCAL_TRIAXIAL_NO_EQUILIBRIUM'\" \"jump SELF triaxial_end\"\n",
      n(t.numerics.stress_tolerance), n(t.numerics.unbalanced_force_tolerance));
  d += "print \"GRAINCAL_TRIAXIAL_ISOTROPIC " + row + "\"\n";
  d += frame;
  // Stage 3: the base stops; the top wall's target is out of reach, so it moves at kp x vel_max.
  d += "fix_modify wzlo servo/integrate stop\n";
  d += fmt::format("fix_modify wzhi servo/target_val {}\n", n(1e9 * p * side * side));
  d += fmt::format("fix_modify wzhi servo/ctrlParam {} 0 0\n", n(load / vel_max));
  d += fmt::format("run {} pre no post no\n", steps.loading);
  d += "print \"GRAINCAL_TRIAXIAL_END " + row + "\"\n";
  d += frame;
  d += "label triaxial_end\nprint \"GRAINCAL_TRIAXIAL_DONE\"\n";
  files[kDeckName] = d;
  return files;
}

}  // namespace graincal::liggghts
