#include "liggghts/impact_deck.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "core/text_file.hpp"
#include "liggghts/output_parser.hpp"
#include "core/pair_coefficients.hpp"
#include "liggghts/deck_writer.hpp"
#include "runner/process.hpp"

namespace graincal::liggghts {
namespace fs = std::filesystem;
namespace {

std::string n(double value) { return number(value, "impact case"); }

// The upper sphere's start height: touching (z = R), or resting at the Hertz static overlap
// under its weight, m g = 4/3 E* sqrt(R) delta^(3/2) (Johnson 1985, eq. 4.23), as
// native::simulate_impact places it.
double start_z(const ImpactCase& c, double youngs_eff) {
  double z0 = c.sphere.radius_m;
  if (c.start_at_static_overlap && !c.other)
    z0 -= std::pow(impact_sphere_mass_kg(c.sphere) * c.gravity_m_s2 / (4.0 / 3.0 * youngs_eff * std::sqrt(c.sphere.radius_m)),
                   2.0 / 3.0);
  if (!c.other) z0 += c.start_gap_m;
  return z0;
}

std::string set_atom(int id, const ImpactSphere& s) {
  return fmt::format("set atom {} diameter {} density {} vx {} vy {} vz {} omegax {} omegay {} omegaz {}\n", id,
                     n(2 * s.radius_m), n(s.material.density_kg_m3), n(s.velocity_m_s.x), n(s.velocity_m_s.y),
                     n(s.velocity_m_s.z), n(s.angular_velocity_rad_s.x), n(s.angular_velocity_rad_s.y),
                     n(s.angular_velocity_rad_s.z));
}

struct Frame {
  long step = 0;
  std::map<int, std::pair<Vec3, Vec3>> xv;  // id -> (x, v)
  std::map<int, Vec3> omega;
};

}  // namespace

ImpactDeck write_impact_deck(const ImpactCase& c) {
  const bool two = c.other.has_value();
  const ElasticMaterial& partner = two ? c.other->material : c.wall;
  const PairCoefficients coeff = mix_pair(c.sphere.material, partner, c.pair);
  const double ma = impact_sphere_mass_kg(c.sphere);
  const double r1 = c.sphere.radius_m, r2 = two ? c.other->radius_m : 0.0;
  const double reff = two ? r1 * r2 / (r1 + r2) : r1;
  const double meff = two ? ma * impact_sphere_mass_kg(*c.other) / (ma + impact_sphere_mass_kg(*c.other)) : ma;

  ImpactDeck deck;
  deck.timestep_s = c.timestep_s;
  if (deck.timestep_s <= 0 && c.linear_normal_stiffness_n_per_m > 0)
    throw ConfigError("impact deck: a linear spring case needs its timestep_s");
  if (deck.timestep_s <= 0) {
    const Vec3 vrel = c.sphere.velocity_m_s - (two ? c.other->velocity_m_s : Vec3{});
    if (std::fabs(vrel.z) <= 0) throw ConfigError("impact deck: give a normal approach speed or a timestep");
    deck.timestep_s = hertz_contact_time_s(meff, reff, coeff.youngs_eff_pa, std::fabs(vrel.z)) /
                      c.steps_per_contact;
  }
  if (c.duration_s > 0) {
    deck.steps = std::max(1L, std::lround(c.duration_s / deck.timestep_s));
    deck.dump_every = deck.steps;  // only the start and the end are checked
  } else {
    deck.steps = 3L * c.steps_per_contact;
    deck.dump_every = 1;
  }
  const double run_s = static_cast<double>(deck.steps) * deck.timestep_s;
  const double z1 = start_z(c, coeff.youngs_eff_pa);

  // The box holds every atom for the whole run: the largest radius four times over, plus the
  // distance the fastest sphere can travel.
  const double r_max = std::max(r1, r2);
  double speed = norm(c.sphere.velocity_m_s);
  if (two) speed = std::max(speed, norm(c.other->velocity_m_s));
  // Gravity can carry two free spheres down; on the wall it cannot (and a tall box costs bins).
  const double reach = 4 * r_max + speed * run_s + (two ? 0.5 * c.gravity_m_s2 * run_s * run_s : 0.0);
  const double zlo = two ? -2 * r2 - reach : -r1;

  std::string d = "# graincal golden impact deck (generated; do not edit)\n";
  d += "atom_style granular\natom_modify map array sort 0 0\nboundary f f f\nnewton off\n";
  d += "communicate single vel yes\nunits si\n";
  d += fmt::format("region domain block {} {} {} {} {} {} units box\n", n(-reach), n(reach), n(-reach), n(reach), n(zlo),
                   n(z1 + reach));
  d += "create_box 2 domain\n";
  d += fmt::format("neighbor {} bin\nneigh_modify delay 0\n", n(0.1 * std::min(r1, two ? r2 : r1)));
  d += "hard_particles yes\n";
  // Type 1: the upper sphere; type 2: the other sphere or the wall.
  const auto pair = [](double v) { return fmt::format("2 {} {} {} {}", n(v), n(v), n(v), n(v)); };
  d += fmt::format("fix m1 all property/global youngsModulus peratomtype {} {}\n",
                   n(c.sphere.material.youngs_modulus_pa()), n(partner.youngs_modulus_pa()));
  d += fmt::format("fix m2 all property/global poissonsRatio peratomtype {} {}\n", n(c.sphere.material.poisson_ratio),
                   n(partner.poisson_ratio));
  d += fmt::format("fix m3 all property/global coefficientRestitution peratomtypepair {}\n", pair(c.pair.restitution));
  d += fmt::format("fix m4 all property/global coefficientFriction peratomtypepair {}\n", pair(c.pair.static_friction));
  d += fmt::format("fix m5 all property/global coefficientRollingFriction peratomtypepair {}\n",
                   pair(c.pair.rolling_friction));
  const bool linear = c.linear_normal_stiffness_n_per_m > 0;
  const std::string model =
      linear ? "model hooke/stiffness tangential history" : contact_model({c.plasticity_ratio, c.cohesion_energy_density_j_m3});
  if (c.plasticity_ratio > 0) d += eepa_property_lines(1 / (1 - c.plasticity_ratio));
  if (c.cohesion_energy_density_j_m3 > 0) d += cohesion_property_line(c.cohesion_energy_density_j_m3);
  if (linear) {
    // hooke/stiffness: k_n, k_t, and gamman, gammat per unit effective mass (absolute_damping off).
    const PairCoefficients spring = impact_linear_pair(c);
    d += fmt::format("fix k1 all property/global kn peratomtypepair {}\n", pair(spring.linear_normal_stiffness_n_per_m));
    d += fmt::format("fix k2 all property/global kt peratomtypepair {}\n", pair(spring.linear_tangential_stiffness_n_per_m));
    d += fmt::format("fix k3 all property/global gamman peratomtypepair {}\n", pair(spring.linear_normal_damping_per_s));
    d += fmt::format("fix k4 all property/global gammat peratomtypepair {}\n", pair(spring.linear_tangential_damping_per_s));
  }
  d += fmt::format("pair_style gran {}\npair_coeff * *\n", model);
  d += fmt::format("timestep {}\n", n(deck.timestep_s));
  d += fmt::format("create_atoms 1 single 0.0 0.0 {} units box\n", n(z1));
  d += set_atom(1, c.sphere);
  if (two) {
    d += fmt::format("create_atoms 2 single 0.0 0.0 {} units box\n", n(-r2));
    d += set_atom(2, *c.other);
  } else {
    d += fmt::format("fix wall all wall/gran {} primitive type 2 zplane 0.0\n", model);
  }
  if (c.gravity_m_s2 > 0) d += fmt::format("fix grav all gravity {} vector 0.0 0.0 -1.0\n", n(c.gravity_m_s2));
  d += "fix integr all nve/sphere\n";
  d += fmt::format("dump d all custom {} {} id x y z vx vy vz omegax omegay omegaz\n", deck.dump_every, kImpactDump);
  d += "dump_modify d sort id format \"%d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\"\n";
  d += "thermo_style custom step atoms ke\nthermo 100000\nthermo_modify lost error norm no\n";
  d += fmt::format("run {}\n", deck.steps);
  d += "print \"GRAINCAL_IMPACT_DONE\"\n";
  deck.files = {{kDeckName, d}};
  return deck;
}

Expected<ImpactResult> parse_impact_dump(const std::string& text, const ImpactCase& c,
                                                 const ImpactDeck& deck, const std::string& source_name) {
  std::vector<Frame> frames;
  std::istringstream in(text);
  std::string line;
  enum class Next { none, step, atoms } next = Next::none;
  while (std::getline(in, line)) {
    if (line.rfind("ITEM: TIMESTEP", 0) == 0) {
      next = Next::step;
      continue;
    }
    if (line.rfind("ITEM: ATOMS", 0) == 0) {
      while (!line.empty() && (line.back() == ' ' || line.back() == '\r')) line.pop_back();
      if (line != "ITEM: ATOMS id x y z vx vy vz omegax omegay omegaz")
        return fail(Failure::Kind::parse, fmt::format("{}: unexpected columns '{}'", source_name, line));
      next = Next::atoms;
      continue;
    }
    if (line.rfind("ITEM:", 0) == 0) {
      next = Next::none;
      continue;
    }
    if (next == Next::step) {
      frames.push_back({});
      frames.back().step = std::stol(line);
      next = Next::none;
    } else if (next == Next::atoms && !frames.empty()) {
      std::istringstream row(line);
      int id = 0;
      double v[9];
      if (!(row >> id)) continue;
      for (double& x : v)
        if (!(row >> x) || !std::isfinite(x))
          return fail(Failure::Kind::nan, fmt::format("{}: bad atom row '{}'", source_name, line));
      frames.back().xv[id] = {{v[0], v[1], v[2]}, {v[3], v[4], v[5]}};
      frames.back().omega[id] = {v[6], v[7], v[8]};
    }
  }
  const std::size_t atoms = c.other ? 2 : 1;
  if (frames.size() < 2 || frames.back().xv.size() != atoms || frames.front().xv.size() != atoms)
    return fail(Failure::Kind::parse, fmt::format("{}: {} frames, expected at least 2 with {} atoms", source_name,
                                                  frames.size(), atoms));

  ImpactResult r;
  r.timestep_s = deck.timestep_s;
  const auto overlap = [&](const Frame& f) {
    const Vec3 x1 = f.xv.at(1).first;
    if (!c.other) return c.sphere.radius_m - x1.z;
    return c.sphere.radius_m + c.other->radius_m - norm(x1 - f.xv.at(2).first);
  };
  bool touched = false;
  long contact_steps = 0;
  for (std::size_t k = 1; k < frames.size(); ++k) {
    const double o = overlap(frames[k]);
    if (o > 0 && !r.separated) {
      touched = true;
      ++contact_steps;
      r.max_overlap_m = std::max(r.max_overlap_m, o);
    } else if (o <= 0 && touched) {
      r.separated = true;
    }
  }
  // With one dump per step, the steps in contact are counted as the native kernel counts them.
  r.contact_duration_s = deck.dump_every == 1 ? static_cast<double>(contact_steps) * deck.timestep_s : 0.0;
  const Frame& last = frames.back();
  r.final_overlap_m = overlap(last);
  r.velocity_m_s = last.xv.at(1).second;
  r.angular_velocity_rad_s = last.omega.at(1);
  if (c.other) r.other_velocity_m_s = last.xv.at(2).second;
  // Contact impulse on the upper sphere: momentum change minus the gravity impulse.
  const double m = impact_sphere_mass_kg(c.sphere);
  const double t = static_cast<double>(last.step - frames.front().step) * deck.timestep_s;
  const Vec3 impulse = m * (last.xv.at(1).second - frames.front().xv.at(1).second) - Vec3{0, 0, -m * c.gravity_m_s2 * t};
  r.normal_impulse_n_s = impulse.z;
  r.tangential_impulse_n_s = std::hypot(impulse.x, impulse.y);
  return r;
}

Expected<ImpactResult> run_impact(const ImpactCase& c, const fs::path& dir,
                                          const std::string& executable) {
  const ImpactDeck deck = write_impact_deck(c);
  fs::create_directories(dir);
  for (const auto& [name, text] : deck.files) std::ofstream(dir / name, std::ios::binary) << text;
  fs::remove(dir / kImpactDump);
  ProcessSpec spec{{executable, "-in", kDeckName, "-log", kLogFile}, dir, dir / "screen.txt", 120, {}};
  const ProcessOutcome outcome = run_process(spec);
  const std::string log = read_text_file(dir / kLogFile) + "\n" + read_text_file(dir / "screen.txt");
  if (outcome.failed_to_start) return fail(Failure::Kind::crashed, "could not start " + executable);
  if (outcome.timed_out) return fail(Failure::Kind::timeout, "LIGGGHTS impact deck timed out in " + dir.string());
  if (auto failure = classify_log(log)) {
    failure->message += " (in " + dir.string() + ")";
    return tl::unexpected(*failure);
  }
  if (outcome.exit_code != 0 || !has_line_starting(log, "GRAINCAL_IMPACT_DONE"))
    return fail(Failure::Kind::crashed,
                fmt::format("LIGGGHTS impact deck ended with code {} before its end in {}", outcome.exit_code, dir.string()));
  return parse_impact_dump(read_text_file(dir / kImpactDump), c, deck, (dir / kImpactDump).string());
}

}  // namespace graincal::liggghts
