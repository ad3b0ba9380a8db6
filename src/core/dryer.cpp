#include "core/dryer.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "core/scenario_json.hpp"

namespace graincal {

namespace {
double baffle_angle_rad(const DryerChannel& c) { return c.baffle_angle_deg * std::numbers::pi / 180.0; }
}  // namespace

// The roots sit half a pitch apart from the period's ends, so no baffle crosses them.
double DryerChannel::baffle_root_z_m(std::size_t k) const {
  return (static_cast<double>(k) + 0.5) * baffle_spacing_m + 0.5 * baffle_length_m * std::sin(baffle_angle_rad(*this));
}
double DryerChannel::baffle_tip_x_m() const { return baffle_length_m * std::cos(baffle_angle_rad(*this)); }
double DryerChannel::baffle_tip_z_m(std::size_t k) const {
  return baffle_root_z_m(k) - baffle_length_m * std::sin(baffle_angle_rad(*this));
}

// The cross-section at any point of the axis is the disc of the nearest member: with the
// members c = (aspect - 1) r apart, pi integral of (r^2 - u^2) over the three pieces gives
// pi (2 r^2 c - c^3 / 6 + 4 r^3 / 3) (4/3 pi r^3 at c = 0; valid while c < 2 r).
double DryerGrain::volume_m3() const {
  const double r = member_radius_m, c = (clump_aspect_ratio - 1) * r;
  return std::numbers::pi * (2 * r * r * c - c * c * c / 6 + 4 * r * r * r / 3);
}

ElasticMaterial dryer_flow_particle(const DryerTest& t) {
  ElasticMaterial m = t.material.particle;
  m.shear_modulus_pa *= t.numerics.stiffness_scale;
  return m;
}

double dryer_timestep_s(const DryerTest& t) {
  return t.numerics.timestep_fraction * rayleigh_time_s(dryer_flow_particle(t), t.grain.member_radius_m);
}

std::optional<DryerProblem> find_dryer_problem(const DryerTest& t) {
  const DryerChannel& c = t.channel;
  const DryerGrain& g = t.grain;
  const DryerFlow& f = t.flow;
  const double length = g.length_m();
  auto problem = [](std::string section, std::string field, std::string message) {
    return std::optional<DryerProblem>(DryerProblem{std::move(section), std::move(field), std::move(message)});
  };
  if (!(g.member_radius_m > 0)) return problem("grain", "member_radius_m", "must be > 0");
  if (!(g.clump_aspect_ratio >= 1 && g.clump_aspect_ratio < 3)) return problem("grain", "clump_aspect_ratio", "must be in [1, 3)");
  if (!(c.width_m >= 3 * length))
    return problem("apparatus", "width_m", fmt::format("{} m is below three grain lengths ({:.4g} m)", c.width_m, 3 * length));
  if (!(c.depth_m >= 2.5 * g.member_radius_m))
    return problem("apparatus", "depth_m",
                   fmt::format("{} m is below 2.5 member radii ({:.4g} m): no grain fits", c.depth_m, 2.5 * g.member_radius_m));
  if (c.baffle_count < 1) return problem("apparatus", "baffle_count", "must be >= 1");
  if (!(c.baffle_angle_deg > 0 && c.baffle_angle_deg <= 90)) return problem("apparatus", "baffle_angle_deg", "must be in (0, 90]");
  if (!(c.baffle_length_m > 0)) return problem("apparatus", "baffle_length_m", "must be > 0");
  if (!(c.baffle_tip_x_m() <= c.width_m - 2 * length))
    return problem("apparatus", "baffle_length_m",
                   fmt::format("the baffles reach x = {:.4g} m, leaving less than two grain lengths of the {} m width open",
                               c.baffle_tip_x_m(), c.width_m));
  if (!(c.baffle_length_m * std::sin(baffle_angle_rad(c)) <= c.baffle_spacing_m - 2 * length))
    return problem("apparatus", "baffle_spacing_m",
                   fmt::format("{} m leaves less than two grain lengths between a baffle's tip and the next root", c.baffle_spacing_m));
  if (!(f.settle_s > 0)) return problem("flow", "settle_s", "must be > 0");
  if (!(f.warm_up_s >= 0)) return problem("flow", "warm_up_s", "must be >= 0");
  if (!(f.sample_interval_s > 0)) return problem("flow", "sample_interval_s", "must be > 0");
  if (!(f.dead_zone_interval_s >= f.sample_interval_s))
    return problem("flow", "dead_zone_interval_s", "must not be below sample_interval_s");
  if (!(f.measure_s >= 2 * f.dead_zone_interval_s)) return problem("flow", "measure_s", "must cover two dead-zone intervals");
  if (!(f.dead_speed_fraction > 0 && f.dead_speed_fraction < 1)) return problem("flow", "dead_speed_fraction", "must be in (0, 1)");
  if (!(f.bin_size_m > 0 && f.bin_size_m <= c.width_m)) return problem("flow", "bin_size_m", "must be in (0, width_m]");
  if (!(f.fill_solid_fraction > 0 && f.fill_solid_fraction <= 0.7))
    return problem("flow", "fill_solid_fraction", "must be in (0, 0.7]");
  if (!(t.numerics.timestep_fraction > 0 && t.numerics.timestep_fraction <= 0.5))
    return problem("numerics", "timestep_fraction", "must be in (0, 0.5]");
  if (!(t.numerics.stiffness_scale > 0 && t.numerics.stiffness_scale <= 1))
    return problem("numerics", "stiffness_scale", "must be in (0, 1]");
  if (!(t.grain_wall_friction >= 0)) return problem("sweep", "grain_wall_friction", "must be >= 0");
  if (!(t.particle_friction >= 0)) return problem("sweep", "particle_friction", "must be >= 0");
  return std::nullopt;
}

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(TransitTimes, passages, grains_without_passage, mean_s, sd_s, p10_s, p50_s, p90_s)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(FlowField, nx, nz, bin_x_m, bin_z_m, velocity_x_m_s, velocity_z_m_s, solid_fraction,
                                   mean_grain_speed_m_s)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(DryerResult, grain_count, grain_mass_kg, timestep_s, steps, mass_flow_kg_s,
                                   mass_flow_counted_kg_s, mass_flow_first_half_kg_s, mass_flow_second_half_kg_s,
                                   mean_grain_speed_m_s, dead_zone_fraction, transit, field, weight_n,
                                   steel_wall_force_z_n, baffle_force_z_n, smooth_wall_force_z_n,
                                   momentum_change_z_kg_m_s, window_s, max_overlap_ratio, wall_time_s)

nlohmann::json to_json(const DryerTest& t) {
  const DryerChannel& c = t.channel;
  const DryerFlow& f = t.flow;
  const DryerNumerics& n = t.numerics;
  return {{"apparatus", "dryer_channel"},
          {"channel",
           {{"width_m", c.width_m}, {"depth_m", c.depth_m}, {"baffle_count", c.baffle_count},
            {"baffle_spacing_m", c.baffle_spacing_m}, {"baffle_angle_deg", c.baffle_angle_deg},
            {"baffle_length_m", c.baffle_length_m}}},
          {"grain", {{"member_radius_m", t.grain.member_radius_m}, {"clump_aspect_ratio", t.grain.clump_aspect_ratio}}},
          {"material", to_json(t.material)},
          {"flow",
           {{"settle_s", f.settle_s}, {"warm_up_s", f.warm_up_s}, {"measure_s", f.measure_s},
            {"sample_interval_s", f.sample_interval_s}, {"dead_zone_interval_s", f.dead_zone_interval_s},
            {"dead_speed_fraction", f.dead_speed_fraction}, {"bin_size_m", f.bin_size_m},
            {"fill_solid_fraction", f.fill_solid_fraction}}},
          {"numerics",
           {{"timestep_fraction", n.timestep_fraction}, {"stiffness_scale", n.stiffness_scale}}},
          {"grain_wall_friction", t.grain_wall_friction},
          {"particle_friction", t.particle_friction},
          {"packing_seed", t.packing_seed}};
}

nlohmann::json to_json(const DryerResult& result) { return nlohmann::json(result); }

DryerResult dryer_result_from_json(const nlohmann::json& json) { return json.get<DryerResult>(); }

}  // namespace graincal
