#pragma once
// What the pea REV study reads from one cuboid-chamber test
// (seeds/pea_rev_uniaxial_compression_brief.md): pure functions of a ChamberResult.
#include <vector>

#include "core/chamber.hpp"

namespace graincal {


// One branch, row by row: sigma_z = lid force / (width thickness); the lateral pressures are
// the mean normal force of the two walls of normal x (y) over their area in contact with the
// bed, thickness (width) times the lid's height (less the floor gap for the walls of normal y).
struct ChamberBranch {
  std::vector<double> volumetric_strain;  // (H0 - lid z) / H0: the box's sides do not move
  std::vector<double> sigma_z_pa;
  std::vector<double> lateral_x_pa, lateral_y_pa;
  std::size_t size() const { return sigma_z_pa.size(); }
};

struct StepModulus {
  double sigma_z_pa = 0;  // the window's centre
  double modulus_pa = 0;
};

struct ChamberObservables {
  double porosity = 0;          // of the levelled bed, before the lid
  double seated_height_m = 0;   // H0
  double peak_sigma_z_pa = 0;
  double peak_strain = 0;
  ChamberBranch loading, unloading;
  // First part of unloading: the constrained modulus d sigma_z / d eps, the lateral ratio
  // k_L = d sigma_lateral / d sigma_z (the mean of the x and y pressures) and Young's modulus
  // from both, E = M (1 - 2 k_L^2 / (1 + k_L)) (youngs_from_constrained_modulus_pa).
  double unloading_constrained_modulus_pa = 0;
  double unloading_lateral_ratio = 0;
  double effective_modulus_pa = 0;
  double k_x = 0, k_y = 0;  // lateral over vertical pressure at ratio_pressure_pa, loading
  std::vector<StepModulus> step_moduli;  // loading, per window of sigma_z
  // Static balance at the peak: |base + wall friction - lid - weight| over the lid force.
  double peak_force_balance_error = 0;
};

// k_x and k_y where the rising branch first reaches sigma_z (linear between rows); NaN where
// it never does.
struct LateralRatios {
  double k_x = 0, k_y = 0;
};
LateralRatios lateral_ratios_at(const ChamberBranch& loading, double sigma_z_pa);

// Throws std::invalid_argument for a result without a loading and an unloading branch.
ChamberObservables observe_chamber(const ChamberResult& result, const CuboidChamber& chamber,
                                   const ChamberAnalysisSettings& settings = {});

}  // namespace graincal
