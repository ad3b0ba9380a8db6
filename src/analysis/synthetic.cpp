#include "analysis/synthetic.hpp"

#include <algorithm>
#include <cmath>

#include "analysis/objective.hpp"

namespace graincal {

Curve laboratory_curve(const SimulationResult& result, const Scenario& s) {
  Curve curve;
  const auto& t = result.series;
  double z0 = 0, time = 0;
  bool started = false;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t.stage[k] < static_cast<int>(Stage::preload)) continue;
    if (!started) {
      z0 = t.piston_z_m[k];
      started = true;
    } else {
      const double speed = t.stage[k] == static_cast<int>(Stage::preload)   ? s.protocol.preload_speed_m_s
                           : t.stage[k] == static_cast<int>(Stage::loading) ? s.protocol.loading_speed_m_s
                                                                             : s.protocol.unloading_speed_m_s;
      time += std::abs(t.piston_z_m[k] - t.piston_z_m[k - 1]) / speed;
    }
    curve.time_s.push_back(time);
    curve.displacement_m.push_back(z0 - t.piston_z_m[k] + s.compliance_m_per_n * t.piston_force_n[k]);
    curve.force_n.push_back(t.piston_force_n[k]);
  }
  return curve;
}

Curve average_laboratory_curves(const std::vector<Curve>& curves, const Scenario& s, int points) {
  if (curves.size() == 1) return curves.front();
  std::vector<Branches> branches;
  double peak = INFINITY, end = 0;
  for (const auto& c : curves) {
    branches.push_back(split_branches(c, s.protocol.preload_force_n));
    peak = std::min(peak, branches.back().peak_force_n);
    double low = INFINITY;
    for (double f : branches.back().unloading.force_n) low = std::min(low, f);
    end = std::max(end, low);
  }
  std::vector<double> up, down;
  for (int k = 0; k < points; ++k) {
    const double w = static_cast<double>(k) / (points - 1);
    up.push_back(s.protocol.preload_force_n + w * (peak - s.protocol.preload_force_n));
    down.push_back(peak - w * (peak - end));
  }
  std::vector<double> load(up.size(), 0), unload(down.size(), 0);
  for (const auto& b : branches) {
    const auto l = displacement_at_forces(b.loading, up), u = displacement_at_forces(b.unloading, down);
    for (std::size_t k = 0; k < l.size(); ++k) load[k] += l[k] / static_cast<double>(branches.size());
    for (std::size_t k = 0; k < u.size(); ++k) unload[k] += u[k] / static_cast<double>(branches.size());
  }
  Curve mean;
  double time = 0;
  const auto append = [&](double d, double f, double speed) {
    if (!mean.displacement_m.empty()) time += std::abs(d - mean.displacement_m.back()) / speed;
    mean.time_s.push_back(time);
    mean.displacement_m.push_back(d);
    mean.force_n.push_back(f);
  };
  for (std::size_t k = 0; k < up.size(); ++k)
    if (std::isfinite(load[k])) append(load[k], up[k], s.protocol.loading_speed_m_s);
  for (std::size_t k = 1; k < down.size(); ++k)
    if (std::isfinite(unload[k])) append(unload[k], down[k], s.protocol.unloading_speed_m_s);
  return mean;
}

Curve blank_run_curve(const FrameCompliance& frame, double max_force_n, double speed_m_s, int points) {
  Curve clean;
  for (int k = 0; k <= 2 * points; ++k) {
    const double force = max_force_n * (k <= points ? k : 2 * points - k) / points;
    const double x = frame.travel_m(force);
    // A stiff frame travels little per step; the machine's clock still advances (1 ms).
    const double t = clean.size() == 0 ? 0.0 : clean.time_s.back() + std::abs(x - clean.displacement_m.back()) / speed_m_s + 1e-3;
    clean.time_s.push_back(t);
    clean.displacement_m.push_back(x);
    clean.force_n.push_back(force);
  }
  return clean;
}

}  // namespace graincal
