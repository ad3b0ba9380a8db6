#include "analysis/force_grid.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace graincal {

std::vector<double> force_grid(double from_n, double to_n, std::size_t count) {
  if (count == 0) throw ConfigError("a force grid needs at least one point");
  std::vector<double> grid(count);
  for (std::size_t i = 0; i < count; ++i)
    grid[i] = from_n + (to_n - from_n) * static_cast<double>(i + 1) / static_cast<double>(count);
  return grid;
}

ForceGrid make_force_grid(const Branches& measured, const Protocol& protocol, const ObjectiveSettings& settings) {
  ForceGrid grid;
  const int n = settings.grid_points;
  const double top = kFitForceGrid.top_fraction * std::min(measured.peak_force_n, protocol.target_force_n);
  const double bottom_load = protocol.preload_force_n + settings.loading_start_fraction * (top - protocol.preload_force_n);
  double min_unload = top;
  for (double f : measured.unloading.force_n) min_unload = std::min(min_unload, f);
  const double bottom_unload =
      std::max(protocol.end_force_n, min_unload) + kFitForceGrid.unloading_floor_fraction * (top - protocol.end_force_n);
  for (int k = 0; k < n; ++k) {
    const double w = static_cast<double>(k) / (n - 1);
    grid.loading_force_n.push_back(bottom_load + w * (top - bottom_load));
    grid.unloading_force_n.push_back(top - w * (top - bottom_unload));
  }
  return grid;
}

std::vector<double> diagnosis_loading_grid(const Protocol& p, std::size_t points) {
  const double top = p.preload_force_n + kDiagnosisForceGrid.top_fraction * (p.target_force_n - p.preload_force_n);
  return force_grid(p.preload_force_n, top, points);
}

std::vector<double> diagnosis_unloading_grid(const Protocol& p, std::size_t points) {
  const double top = p.preload_force_n + kDiagnosisForceGrid.top_fraction * (p.target_force_n - p.preload_force_n);
  return force_grid(top, p.end_force_n + kDiagnosisForceGrid.unloading_floor_fraction * (p.target_force_n - p.end_force_n),
                    points);
}

}  // namespace graincal
