#pragma once
// The Scenario: plain data holding every number one simulation needs, in SI units.
// Both engines (LIGGGHTS deck writer and native kernel) read only a Scenario.
#include <cstdint>
#include <string>
#include <vector>

namespace graincal {

struct ElasticMaterial {
  std::string name;
  double shear_modulus_pa = 0;
  double poisson_ratio = 0;
  double density_kg_m3 = 0;
  double youngs_modulus_pa() const { return 2.0 * shear_modulus_pa * (1.0 + poisson_ratio); }
};

// Properties of one contact pair (particle-particle or particle-wall).
struct PairProperties {
  double restitution = 0.5;       // coefficient of restitution c_r (normal)
  double static_friction = 0.5;   // Coulomb coefficient mu_s
  double rolling_friction = 0.0;  // CDT rolling-friction coefficient mu_r
};

struct MaterialSet {
  std::string name;
  ElasticMaterial particle;
  ElasticMaterial wall;
  PairProperties particle_particle;
  PairProperties particle_wall;
  std::string source;  // provenance of the numbers
};

// Particle sizes as a discrete distribution: radius_m[i] with mass fraction mass_fraction[i]
// (fractions sum to 1). A continuous range is discretised into classes by the loader.
struct SizeDistribution {
  std::vector<double> radius_m;  // of the volume-equivalent sphere of each class
  std::vector<double> mass_fraction;
  // Grain shape: 1 = spheres; > 1 = rigid 3-sphere clumps in a row (the dryer paper's
  // 3-sphere grain; mixed_flow_dryer_particle_motion.txt) of length / width = aspect ratio,
  // each of the volume of its class's sphere. Below 3, where the outer spheres part.
  double clump_aspect_ratio = 1.0;
  double mean_radius_m() const;  // mass-weighted
  double min_radius_m() const;
  double max_radius_m() const;
  bool clumps() const { return clump_aspect_ratio > 1.0; }
  // The radius of a clump's member spheres over that of the volume-equivalent sphere (1 for
  // spheres); the contacts, and so the Rayleigh time step, see the member spheres.
  double member_radius_factor() const;
  double min_contact_radius_m() const { return member_radius_factor() * min_radius_m(); }
};

// A 3-sphere clump of member radius r, centres at 0 and +-d with d = (alpha - 1) r: by
// inclusion-exclusion its volume is 3 V_s - 2 V_lens(d) (the outer pair's lens lies inside
// the middle sphere), with the lens of two spheres V_lens(d) = pi (4r + d)(2r - d)^2 / 12:
//   V = r^3 [4 pi - (pi / 6)(3 + alpha)(3 - alpha)^2].
double clump_volume_factor(double aspect_ratio);

// The cuboid chamber of the pea REV study (seeds/pea_rev_uniaxial_compression_brief.md): a box
// of steel walls, a lid from the top. x across the width, y across the adjustable thickness,
// z up; the box is centred on the z axis with its floor at z = 0.
struct CuboidChamber {
  double width_m = 0.12;
  double height_m = 0.12;
  double thickness_m = 0.044;
  // The two adjustable walls (normal y) stand this far above the floor; a grain below their
  // bottom edge touches the edge.
  double wall_floor_gap_m = 0.001;
  double fill_height_m = 0.12;  // the poured bed is levelled here
  // The stream falls against the x = -width/2 wall over this fraction of the width (the
  // brief's eccentric pour); 1: over the whole box.
  double pour_width_fraction = 0.5;
};

// The apparatus of a calibration test: the cylinder oedometer (a steel cylinder, base at
// z = 0, piston from the top), or the cuboid chamber with its lid as the piston (a test of
// `calib fit` beside oedometer tests: a joint fit of both).
enum class ApparatusType { cylinder_oedometer, cuboid_chamber };

struct Oedometer {
  Oedometer() = default;
  // A cylinder oedometer.
  Oedometer(double diameter, double height, double fill_height)
      : diameter_m(diameter), height_m(height), fill_height_m(fill_height) {}
  ApparatusType type = ApparatusType::cylinder_oedometer;
  double diameter_m = 0.1;
  double height_m = 0.08;
  double fill_height_m = 0.06;  // the bed is levelled to this height before loading
  CuboidChamber chamber;        // the cuboid chamber's box (height and fill height as above)
  bool is_chamber() const { return type == ApparatusType::cuboid_chamber; }
  // The narrowest width across the bed: the diameter, or the chamber's thickness.
  double narrowest_width_m() const;
};

// The Instron protocol, at laboratory speeds.
struct Protocol {
  double preload_force_n = 100;
  double preload_speed_m_s = 25e-3 / 60;  // 25 mm/min
  double target_force_n = 785;
  double loading_speed_m_s = 500e-3 / 60;  // 500 mm/min
  double unloading_speed_m_s = 500e-3 / 60;
  double end_force_n = 10;
};

// How a sample is filled; part of the model (the packing depends on it).
struct FillSettings {
  double insertion_height_m = 0;  // top of insertion region; 0: the cylinder height
  double insertion_time_s = 0.3;  // particles are inserted over this time
  double settle_time_s = 0.3;     // settling after insertion and again after levelling
  double kinetic_energy_settled_j_per_particle = 1e-9;  // settle ends earlier below this
  // The lab's pour from above the rim (a funnel or a scoop): every grain is released already
  // falling at sqrt(2 g h), the speed of a free fall from this height. 0: released at rest.
  double pour_drop_height_m = 0;
  // true: fill with the reference material (fixed values) so that every parameter set
  // compresses the same packing for a given seed; false: fill with the candidate parameters.
  bool fill_with_reference_material = true;
};

struct Numerics {
  double timestep_rayleigh_fraction = 0.25;  // dt = fraction * Rayleigh time (seeds' formula)
  double piston_speedup = 2.4;   // simulated loading/unloading speed = lab speed * this
  double preload_speedup = 20;   // simulated approach and preload speed = lab speed * this
  // > 0: the piston approaches the bed at preload speed * this until its first contact force,
  // then preloads at the preload speed (the approach is not measured: the curve starts at the
  // preload). 0: the whole approach at the preload speed.
  double approach_speedup = 0;
  double output_interval_s = 2e-4;  // one output row per this much simulated time
  double wall_time_limit_s = 1800;  // a run taking longer is stopped and reported as hung
  int perturbation_replicates = 1;  // compressions per packing seed (see Scenario::perturbation)
  // true: the LIGGGHTS compression deck also writes `dump custom/vtk` frames (vtk/particles_*.vtp:
  // position, radius, velocity, omega, force, coordination from compute contact/atom) every
  // vtk_interval_s. Off by default: the frames cost time and disk, calibrations need none.
  bool vtk_output = false;
  double vtk_interval_s = 5e-3;
  FillSettings fill;
};

// The compression deck re-settles a read packing this long with the scenario's material
// before the piston moves (the grains now carry the candidate stiffness);
// native::PackingSettle::like_liggghts_deck does the same.
inline constexpr double kCompressionSettleTime_s = 0.02;

struct Scenario {
  MaterialSet material;
  MaterialSet fill_material;  // used for filling (equals material unless fill with reference)
  SizeDistribution sizes;
  Oedometer apparatus;
  Protocol protocol;
  Numerics numerics;
  std::uint32_t packing_seed = 1;
  // Perturbation replicate of the same packing: the piston starts this many 0.1 um higher.
  // The compression of a grain bed is chaotic (runs differing in the 15th digit of G differ
  // by ~1.5 % in displacement); averaging a few perturbed runs averages that noise out.
  std::uint32_t perturbation = 0;
  double sample_mass_kg = 0;  // fill mass where known (0: fill to fill_height)
  double compliance_m_per_n = 0;  // machine compliance added to displacement (an Effect)
  // Contact plasticity (an Effect): the EEPA plasticity ratio lambda_p = 1 - k1/k2 of the
  // compression's normal contacts (LIGGGHTS `edinburgh`). 0: the elastic Hertz baseline, and
  // then neither the decks nor the scenario's JSON (the cache key) mention it.
  double contact_plasticity_ratio = 0;
  // Cohesion (an Effect): the SJKR cohesion energy density k of the compression's contacts,
  // grain-grain and grain-wall: an attraction k A over each contact's area A (LIGGGHTS
  // `cohesion sjkr`, cohesion_model_sjkr.h): moist or oily seed sticks. 0: none, and then
  // neither the decks nor the scenario's JSON mention it.
  double cohesion_energy_density_j_m3 = 0;
};

// Rayleigh time of the seeds' formula: T_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766),
// evaluated for the smallest particle (sunflower_oedometer_calibration.txt,
// mixed_flow_dryer_particle_motion.txt).
double rayleigh_time_s(const ElasticMaterial& particle, double radius_m);
// The compression runs at the fraction of the material's Rayleigh time; the fill at that of
// the fill material, so that a shared fill does not depend on the candidate parameters.
double timestep_s(const Scenario& scenario);
// The downward speed of a grain at its release: sqrt(2 g h) for the fill's pour drop height.
double release_speed_m_s(const FillSettings& fill);
double fill_timestep_s(const Scenario& scenario);

}  // namespace graincal
