#pragma once
// The force grids on which measured and simulated curves are compared, point for point. The
// protocol bounds both branches by forces (preload -> target -> end force), so every curve
// spans the same force range while its displacement is what differs. Each grid stops short of
// the peak (the last samples before the reversal are few, and a measured peak may fall short
// of the target by the load noise) and short of the end force. The fit's grid adapts to the
// measured curve it is fitted to; the diagnosis's is fixed by the protocol, so that a lab test
// and every prediction, bed and replicate share its points.
#include <cstddef>
#include <vector>

#include "core/curve.hpp"
#include "core/job.hpp"
#include "core/scenario.hpp"

namespace graincal {

struct ForceGridPolicy {
  double top_fraction;              // the top grid force, as a fraction of the force range below it
  double unloading_floor_fraction;  // the unloading grid stops this fraction of its range above the end force
};
// calib fit: top 0.995 of min(measured peak, target); unloading down to 2 % above the end force.
inline constexpr ForceGridPolicy kFitForceGrid{0.995, 0.02};
// calib diagnose: top at 99 % of preload-to-target; unloading down to 1 % above the end force.
inline constexpr ForceGridPolicy kDiagnosisForceGrid{0.99, 0.01};

// Evenly spaced grid of `count` forces from just above `from_n` up to and including `to_n`
// (the zero point itself carries no information: both curves are zero there).
std::vector<double> force_grid(double from_n, double to_n, std::size_t count);

// The fit objective's grids: `grid_points` each, loading from loading_start_fraction of the
// range above the preload (curves are aligned there), both up to the top of kFitForceGrid.
struct ForceGrid {
  std::vector<double> loading_force_n;    // increasing
  std::vector<double> unloading_force_n;  // decreasing
};
ForceGrid make_force_grid(const Branches& measured, const Protocol& protocol, const ObjectiveSettings& settings);

// The diagnosis's grids of a test (kDiagnosisForceGrid): loading from the preload (exclusive)
// to the top, unloading from the top to just above the end force.
std::vector<double> diagnosis_loading_grid(const Protocol& protocol, std::size_t points);
std::vector<double> diagnosis_unloading_grid(const Protocol& protocol, std::size_t points);

}  // namespace graincal
