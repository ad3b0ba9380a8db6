#pragma once
// LIGGGHTS against the native kernel on the oedometer test, compared with the objective's
// machinery (fit/objective.hpp: simulated_curve, split_branches, displacement_at_forces on
// the objective's force grid, aligned at its first loading force), as the normalised RMSE of
// displacement at equal force (normalised by the reference curve's peak displacement).
//
// Same packing: one LIGGGHTS fill (packing.dump of the fill cache) compressed by the
// LIGGGHTS compression deck and by native::run_oedometer_from_packing with
// PackingSettle::like_liggghts_deck (both switch to the material and settle 0.02 s).
// Independent fills: each engine fills and compresses its own packings for several seeds;
// the mean curves are compared against the seed-scatter band.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/error.hpp"
#include "core/packing.hpp"
#include "core/result.hpp"
#include "core/scenario.hpp"
#include "liggghts/engine.hpp"

namespace graincal::verify {

// 2 %: the bound for the same packing. Both engines integrate the same contact law
// on the same grains, but a dense packing is chaotic: rounding differences between the
// engines' force summation orders grow into different contact networks within a few
// thousand steps, so the curves agree to the sensitivity of one packing, not to rounding.
inline constexpr double kSamePackingNrmse = 0.02;

// Normalised RMSE of curve `b` against the reference curve `a` (both branches, equal weight).
double curve_nrmse(const Scenario& s, const SimulationResult& a, const SimulationResult& b);

struct SamePackingComparison {
  SimulationResult liggghts, native;
  std::filesystem::path packing_dump;
  double nrmse = 0;  // native against LIGGGHTS
};

Expected<SamePackingComparison> compare_same_packing(const Scenario& s, const liggghts::LiggghtsOptions& options,
                                                     const std::filesystem::path& work_dir);

struct IndependentFillComparison {
  std::vector<std::uint32_t> seeds;
  std::vector<SimulationResult> liggghts, native;
  double mean_difference_nrmse = 0;  // native mean curve against the LIGGGHTS mean curve
  double liggghts_scatter_nrmse = 0;  // seed-to-seed standard deviation, same normalisation
  double native_scatter_nrmse = 0;
  // The band the difference of the two means must stay in: twice the standard error of a
  // difference of two means of n seeds, 2 sqrt((s_L^2 + s_N^2) / n) (independent seeds).
  double band_nrmse = 0;
  bool within_band() const { return mean_difference_nrmse <= band_nrmse; }
};

Expected<IndependentFillComparison> compare_independent_fills(const Scenario& s,
                                                              const liggghts::LiggghtsOptions& options,
                                                              const std::vector<std::uint32_t>& seeds,
                                                              const std::filesystem::path& work_dir);

// A packing with no rearrangement to amplify rounding: `columns` columns of `layers` equal
// spheres (radius s.sizes.min_radius_m(), density of s.material) stacked exactly on a ring of
// radius ring_radius_m, at mid-facet angles of the LIGGGHTS piston mesh, far enough apart that
// only the spheres of a column touch (each other, the base and the piston). Every contact
// force is vertical, so both engines compress the same series of contacts the same way, and
// the quasi-static piston height at force F is analytic (column_piston_z_m).
std::vector<Sphere> column_packing(const Scenario& s, int columns, int layers, double ring_radius_m);

// Quasi-static piston height over the columns at piston force F: the top of the stacks,
// 2 R layers, less every contact's overlap (F / columns plus the weight above it), Hertz on
// loading; with s.contact_plasticity_ratio > 0 and peak_force_n > 0, EEPA unloaded from the
// overlaps at peak_force_n (k2 (delta^1.5 - delta_p^1.5) = force, delta_p^1.5 = lambda_p delta_max^1.5);
// with s.cohesion_energy_density_j_m3 > 0, SJKR's attraction over each contact's area.
double column_piston_z_m(const Scenario& s, int columns, int layers, double force_n, double peak_force_n = 0);

struct ColumnComparison {
  SimulationResult liggghts, native;
  double nrmse = 0;  // native against LIGGGHTS
  // An engine's lowest piston height (at its peak force) and last one (at its end force), with
  // the analytic heights at those forces.
  struct Heights {
    double peak_z_m = 0, end_z_m = 0, analytic_peak_z_m = 0, analytic_end_z_m = 0;
  };
  Heights liggghts_heights, native_heights;
};

Expected<ColumnComparison> compare_on_columns(const Scenario& s, int columns, int layers, double ring_radius_m,
                                              const liggghts::LiggghtsOptions& options,
                                              const std::filesystem::path& work_dir);

}  // namespace graincal::verify
