#include "fit/synthetic.hpp"

#include <cmath>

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

}  // namespace graincal
