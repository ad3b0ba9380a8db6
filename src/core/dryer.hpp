#pragma once
// The mixed-flow dryer channel of seeds/mixed_flow_dryer_particle_motion.txt (its Fig. 5): a
// section of the grain channel beside a few baffles (louvres) of one dryer module. A steel wall
// at x = 0 carries the baffles; the wall at x = width is frictionless (the plane of symmetry
// between two rows of baffles); the grain falls under gravity along -z, and what leaves through
// the bottom comes back at the top (a period of baffle_count x baffle_spacing). The slab is
// depth_m thick between two frictionless walls (the paper's flow field is the plane x-z).
// The paper gives no dimensions: every default below is this model's choice
// (docs/decisions/0018-dryer-channel.md).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/scenario.hpp"

namespace graincal {

struct DryerChannel {
  double width_m = 0.050;   // steel wall to the plane of symmetry
  double depth_m = 0.015;   // along y, between frictionless walls
  std::size_t baffle_count = 2;
  double baffle_spacing_m = 0.060;  // vertical pitch of the baffles: the period is count x this
  double baffle_angle_deg = 45;     // below the horizontal, sloping down into the channel
  double baffle_length_m = 0.020;   // along the baffle from its root on the steel wall
  double height_m() const { return static_cast<double>(baffle_count) * baffle_spacing_m; }
  // Baffle k's root (on the steel wall) and tip.
  double baffle_root_z_m(std::size_t k) const;
  double baffle_tip_x_m() const;
  double baffle_tip_z_m(std::size_t k) const;
};

// The paper's grain (its Fig. 4): three equal spheres in a row (core/scenario.hpp
// SizeDistribution::clump_aspect_ratio), length / width = clump_aspect_ratio.
struct DryerGrain {
  double member_radius_m = 1.6e-3;  // width 3.2 mm
  double clump_aspect_ratio = 2.0;        // length 6.4 mm
  double length_m() const { return 2 * clump_aspect_ratio * member_radius_m; }
  double volume_m3() const;  // of the union of the three spheres
};

struct DryerFlow {
  // The channel is filled by pouring onto a temporary floor (settle_s), which then goes; the
  // flow is left to become steady for warm_up_s, then measured for measure_s.
  double settle_s = 0.5;
  double warm_up_s = 1.0;
  double measure_s = 2.0;
  double sample_interval_s = 0.01;
  // Dead zones: the grains whose displacement over dead_zone_interval_s is below
  // dead_speed_fraction of the mean grain's (their mean speed over the interval).
  double dead_zone_interval_s = 0.2;
  double dead_speed_fraction = 0.1;
  double bin_size_m = 0.004;  // of the binned velocity field in the plane x-z
  // The fill: grains to fill the period at this solid fraction (of the free volume).
  double fill_solid_fraction = 0.58;
};

struct DryerNumerics {
  double timestep_fraction = 0.25;  // of the Rayleigh time, the paper's 25 %
  // The grains' shear modulus for this flow, a fraction of the material's: gravity flow
  // stresses are a few hundred pascals, where the flow does not see the stiffness
  // (docs/decisions/0018-dryer-channel.md measures it); 1: the material's.
  double stiffness_scale = 0.01;
  double wall_time_limit_s = 1800;
};

struct DryerTest {
  DryerChannel channel;
  DryerGrain grain;
  MaterialSet material;  // wheat on steel (data/materials/wheat.toml)
  DryerFlow flow;
  DryerNumerics numerics;
  // The case of the sweep: grain-steel (the wall and the baffles) and grain-grain friction.
  double grain_wall_friction = 0.3;
  double particle_friction = 0.3;
  std::uint32_t packing_seed = 1;
};
nlohmann::json to_json(const DryerTest& test);

// The grain's elastic material for the flow: the material's, its shear modulus scaled by
// numerics.stiffness_scale.
ElasticMaterial dryer_flow_particle(const DryerTest& test);
// The time step of a test: numerics.timestep_fraction of the Rayleigh time of a member
// sphere at the scaled shear modulus (both engines).
double dryer_timestep_s(const DryerTest& test);

// What makes a test impossible to run, with the job file's section and field it comes from
// (the job reader names the file and line; the engine refuses the test with it).
struct DryerProblem {
  std::string section, field, message;
};
std::optional<DryerProblem> find_dryer_problem(const DryerTest& test);

// Statistics of the transit times through the section (one period), from every complete
// passage seen in the window; grains that made none are counted apart.
struct TransitTimes {
  std::size_t passages = 0;
  std::size_t grains_without_passage = 0;
  double mean_s = 0, sd_s = 0;
  double p10_s = 0, p50_s = 0, p90_s = 0;
  double coefficient_of_variation() const { return mean_s > 0 ? sd_s / mean_s : 0; }
};

// The time-averaged field on bins of the plane x-z (bin (ix, iz) at index iz * nx + ix).
struct FlowField {
  std::size_t nx = 0, nz = 0;
  double bin_x_m = 0, bin_z_m = 0;
  std::vector<double> velocity_x_m_s, velocity_z_m_s;  // mass-weighted mean
  std::vector<double> solid_fraction;                  // time-averaged
  std::vector<double> mean_grain_speed_m_s;            // of the grains in the bin, over the dead-zone intervals
};

struct DryerResult {
  std::size_t grain_count = 0;
  double grain_mass_kg = 0;
  double timestep_s = 0;
  std::size_t steps = 0;
  // Downward mass flow through a cross-section of the slab: from the grains' momentum (the
  // period's total m v_z over its height, averaged over the samples) and from counting the
  // grains that crossed the period's bottom.
  double mass_flow_kg_s = 0;
  double mass_flow_counted_kg_s = 0;
  double mass_flow_first_half_kg_s = 0, mass_flow_second_half_kg_s = 0;  // steadiness
  double mean_grain_speed_m_s = 0;
  double dead_zone_fraction = 0;  // of the grains, averaged over the intervals
  TransitTimes transit;
  FlowField field;
  // How the weight is carried, means over the window of the vertical forces on the grains:
  // by the steel wall's friction, by the baffles, by the frictionless walls (their damping
  // only). Momentum balance: their sum - weight = (P_z at the end - at the start) / window.
  double weight_n = 0;
  double steel_wall_force_z_n = 0, baffle_force_z_n = 0, smooth_wall_force_z_n = 0;
  double momentum_change_z_kg_m_s = 0;
  double window_s = 0;
  double max_overlap_ratio = 0;  // of the flow (warm-up and window), over the member radius
  double wall_time_s = 0;
};
nlohmann::json to_json(const DryerResult& result);
DryerResult dryer_result_from_json(const nlohmann::json& json);

}  // namespace graincal
