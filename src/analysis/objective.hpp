#pragma once
// Compares simulated replicate curves with a measured curve, branch by branch, on a common
// force grid. Pure computation: no files, no processes.
//
// Why a force grid: the protocol bounds both branches by forces (preload -> target ->
// end force), so every curve spans the same force range, while its displacement range is
// what differs. The residual is the displacement misfit at equal force, normalised by the
// measured peak displacement, so one number compares tests of any size.
#include <string>
#include <vector>

#include "core/curve.hpp"
#include "core/job.hpp"
#include "core/result.hpp"

namespace graincal {

// The piston curve of a simulation from the preload stage on: displacement is piston travel
// plus the machine compliance times the force (a series spring).
Curve simulated_curve(const SimulationResult& result, double compliance_m_per_n = 0);

// Displacement at each force of `forces`, averaged over the samples within half a grid
// spacing (noise-robust for dense data), else interpolated at the first crossing.
std::vector<double> displacement_at_forces(const Curve& branch, const std::vector<double>& forces);


struct BranchComparison {
  std::vector<double> force_n;
  std::vector<double> measured_m;
  std::vector<std::vector<double>> replicate_m;  // [seed][grid point]
  std::vector<double> mean_m, scatter_m;         // mean and standard deviation over seeds
};

struct ScalarComparison {
  std::string name;  // lateral_pressure_ratio | base_to_piston_ratio ([[test]] keys)
  double measured = 0;
  double simulated = 0, scatter = 0;  // the replicates' mean and standard deviation
};

struct TestComparison {
  std::string test;
  double scale_m = 0;  // measured peak displacement: the normaliser
  BranchComparison loading, unloading;
  std::size_t replicates = 0;
  // What the test measured besides the curve (K, base/piston ratio), against the replicates.
  std::vector<ScalarComparison> scalars;
};

struct ObjectiveValue {
  double value = 0;             // weighted mean square of normalised misfit (minimised)
  double nrmse = 0;             // sqrt(value / total weight)
  double seed_scatter_nrmse = 0;  // the same measure for the seed-to-seed scatter
  std::vector<double> residuals;  // mean-curve residuals, weighted: value = sum of squares
  std::vector<std::vector<double>> replicate_residuals;  // [seed] the same for each replicate
  std::vector<std::size_t> scalar_residuals;  // indices of residuals that are not curve points (K, base ratio)
  std::vector<TestComparison> tests;
};

// replicates[t] holds the successful replicate results of test t (common seeds in order).
ObjectiveValue evaluate_objective(const std::vector<TestCase>& tests,
                                  const std::vector<std::vector<SimulationResult>>& replicates,
                                  const ObjectiveSettings& settings);

}  // namespace graincal
