#pragma once
// TestCurves: one oedometer test as the diagnosis sees it, measured or predicted.
// Each branch is displacement at force on a fixed force grid (the same grid for measurement
// and prediction), re-zeroed at the preload force. Metres, newtons, pascals, joules.
#include <map>
#include <string>
#include <vector>

#include "analysis/force_grid.hpp"
#include "core/curve.hpp"
#include "core/observable_registry.hpp"

namespace graincal::diagnosis {

// Which branch an observable belongs to, for the loading-to-unloading hold-out.
bool observable_is_unloading(const std::string& name);

struct BranchCurve {
  std::vector<double> force_n;
  std::vector<double> displacement_m;
  // Seed-scatter standard deviation per point (packing noise band); empty or zeros: unknown.
  std::vector<double> scatter_m;
  std::size_t size() const { return force_n.size(); }
};

struct TestCurves {
  std::string name;             // e.g. "d100_785N"
  double bed_height_m = 0;      // H0, for strains
  double piston_area_m2 = 0;    // for stresses and the unloading modulus
  double zero_force_n = 0;      // the preload force at which displacement is zero
  BranchCurve loading;          // force ascending
  BranchCurve unloading;        // force descending from the peak
  std::map<std::string, double> observables;
  std::map<std::string, double> observable_scatter;  // same units as the observable
  // Degrees of freedom of the scatter estimates (0: unknown or known exactly; see
  // ResidualEntry::band_dof).
  double scatter_dof = 0;
  // Lag-1 correlation of the scatter from one grid point to the next along a branch (0:
  // independent points, or unknown); the runs test of a segment is taken against it.
  double scatter_lag1_correlation = 0;
};

using TestSet = std::vector<TestCurves>;

// Fraction of the unloading force drop that defines the near-linear first unloading
// (used by the unloading modulus and by the segmentation).
inline constexpr double kFirstUnloadingFraction = 0.3;

// The lag-1 correlation, along the branch, of replicates' deviations from their point-wise
// mean, each deviation in units of its point's standard deviation; pooled over the branch
// sets given (each: the replicates of one branch, on one grid). 0 with fewer than 3 replicates.
double replicate_lag1_correlation(const std::vector<std::vector<const BranchCurve*>>& branch_sets);

// (Re)computes the curve-derived observables from the branches.
void derive_curve_observables(TestCurves& test);

// Linear interpolation of y(x) at x0 on a monotone (ascending or descending) x.
double interpolate(const std::vector<double>& x, const std::vector<double>& y, double x0);

// A measured or simulated curve resampled onto force grids: the displacement where the force
// first reaches each loading grid force, and, after the peak, first falls to each unloading
// grid force. Builds the TestCurves a real engine or an Instron export plugs in with.
TestCurves resample_branches(const std::string& name, const Branches& branches,
                             const std::vector<double>& loading_grid_n,
                             const std::vector<double>& unloading_grid_n, double bed_height_m,
                             double piston_area_m2, double preload_force_n);


}  // namespace graincal::diagnosis
