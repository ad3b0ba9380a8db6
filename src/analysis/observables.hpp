#pragma once
// Scalar observables of one oedometer test, from a load-displacement Curve plus the
// apparatus or from a SimulationResult. SI units throughout: m, N, Pa, J, kg/m3.
//
// Conventions: displacement is piston travel, positive in compression, zeroed at the preload
// point (as split_branches does); the curve runs through loading to the peak force and then
// unloading. Stress sigma_z = F / A with A = pi D^2 / 4; strain eps = displacement / H with
// H the fill height (the bed height before loading; small-strain engineering strain).
// A quantity that cannot be formed (target force never reached, too few points) is NaN.
#include <cstddef>
#include <vector>

#include "core/curve.hpp"
#include "core/result.hpp"
#include "core/scenario.hpp"
#include "core/wall_pressure.hpp"

namespace graincal {

// ---- Geometry and conversions --------------------------------------------------------------
double vertical_stress_pa(double force_n, const Oedometer& apparatus);      // F / A
double engineering_strain(double displacement_m, const Oedometer& apparatus);  // d / H_fill
// cross_section_area_m2 and lateral_pressure_pa: core/wall_pressure.hpp.

// Index of the (first) largest force.
std::size_t peak_force_index(const std::vector<double>& force_n);

// ---- From a curve --------------------------------------------------------------------------

// Displacement where the force first reaches target_force_n, interpolated linearly between
// samples (the "peak displacement" at the protocol's target force).
double displacement_at_force_m(const Curve& curve, double target_force_n);
double strain_at_force(const Curve& curve, const Oedometer& apparatus, double target_force_n);

// Secant loading modulus sigma_peak / eps_peak at the peak force.
double secant_modulus_pa(const Curve& curve, const Oedometer& apparatus);

// Effective elastic (unloading) modulus, EN 1991-4:2006 Annex C: the slope d sigma / d eps of
// the first, near-linear part of unloading, here the least-squares slope over the samples
// from the peak until the force has dropped by top_fraction of the whole unloading force drop.
double unloading_modulus_pa(const Curve& curve, const Oedometer& apparatus, double top_fraction = 0.3);

// Strain left at the end of unloading (the last sample).
double residual_strain(const Curve& curve, const Oedometer& apparatus);

// Hysteresis loop area: work of loading minus work recovered on unloading,
// int F dd (loading) - int F dd (unloading), as one trapezoidal integral along the path
// (the unloading branch runs backwards). The part below the end force is not closed.
double hysteresis_area_j(const Curve& curve);

// ---- From a simulation ---------------------------------------------------------------------

// Young's modulus from the constrained (oedometric) modulus M = d sigma_z / d eps and the
// lateral ratio k = d sigma_lateral / d sigma_z. For an isotropic linear elastic bed under
// lateral constraint k = nu / (1 - nu), so nu = k / (1 + k), and
// E = M (1 + nu)(1 - 2 nu) / (1 - nu) = M (1 - 2 k^2 / (1 + k))  (Wiacek et al. 2012,
// Powder Technol. 217:435; e.g. Timoshenko and Goodier 1970, sec. 84).
double youngs_from_constrained_modulus_pa(double constrained_modulus_pa, double lateral_ratio);

// The same per output step within one stage: E_i = H (d sigma_z / d v)(1 - 2 k^2 / (1 + k))
// with v the piston travel, H the current bed height (piston_z), sigma_z from the piston
// force and k = d sigma_lateral / d sigma_z, sigma_lateral = F_radial / (pi D H). One value
// per pair of consecutive rows of that stage; NaN where the piston or the stress did not move.
std::vector<double> incremental_youngs_modulus_pa(const TimeSeries& series, const Oedometer& apparatus,
                                                  Stage stage);

// K = sigma_lateral / sigma_z at the row of peak piston force.
double lateral_pressure_ratio_at_peak(const TimeSeries& series, const Oedometer& apparatus);

// Base force / piston force at the row of peak piston force (1 - the share the wall carries).
double base_to_piston_force_ratio_at_peak(const TimeSeries& series);

// Bulk density after filling, m / (A h) with h the bed height after filling (the fill height
// when the engine did not report one).
double bulk_density_after_fill_kg_m3(const SimulationResult& result, const Oedometer& apparatus);

// Porosity after filling, 1 - rho_bulk / rho_particle (solid particles).
double porosity_after_fill(const SimulationResult& result, const Oedometer& apparatus,
                           double particle_density_kg_m3);

// The piston force-displacement curve of the loading and unloading stages, displacement
// measured from the piston height at the first loading row (the end of preload).
Curve compression_curve(const TimeSeries& series);

}  // namespace graincal
