#include "core/packing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>

namespace graincal {

double Packing::total_mass_kg() const {
  double mass = 0;
  for (const auto& s : spheres) mass += s.density_kg_m3 * 4.0 / 3.0 * std::numbers::pi * std::pow(s.radius_m, 3);
  return mass;
}

double Packing::solid_volume_m3() const {
  double volume = 0;
  for (const auto& s : spheres) volume += 4.0 / 3.0 * std::numbers::pi * std::pow(s.radius_m, 3);
  return volume;
}

double Packing::top_m() const {
  double top = 0;
  for (const auto& s : spheres) top = std::max(top, s.z_m + s.radius_m);
  return top;
}

OverlapStats overlap_stats(const Packing& packing, double cylinder_radius_m, double piston_z_m) {
  OverlapStats stats;
  const auto& spheres = packing.spheres;
  stats.coordination.assign(spheres.size(), 0);
  if (spheres.empty()) return stats;
  double max_radius = 0;
  for (const auto& s : spheres) max_radius = std::max(max_radius, s.radius_m);
  // Cell list with cells of one diameter: every touching pair sits in neighbouring cells.
  const double cell = 2 * max_radius;
  auto key = [](long i, long j, long k) { return (i * 73856093L) ^ (j * 19349663L) ^ (k * 83492791L); };
  auto index = [&](double v) { return static_cast<long>(std::floor(v / cell)); };
  std::unordered_multimap<long, std::size_t> cells;
  for (std::size_t n = 0; n < spheres.size(); ++n)
    cells.emplace(key(index(spheres[n].x_m), index(spheres[n].y_m), index(spheres[n].z_m)), n);
  double sum_ratio = 0;
  auto record = [&](double overlap, double radius, std::size_t a, std::size_t b) {
    const double ratio = overlap / radius;
    stats.max_ratio = std::max(stats.max_ratio, ratio);
    sum_ratio += ratio;
    ++stats.contacts;
    ++stats.coordination[a];
    if (b != a) ++stats.coordination[b];
  };
  for (std::size_t a = 0; a < spheres.size(); ++a) {
    const auto& s = spheres[a];
    const long ci = index(s.x_m), cj = index(s.y_m), ck = index(s.z_m);
    for (long di = -1; di <= 1; ++di)
      for (long dj = -1; dj <= 1; ++dj)
        for (long dk = -1; dk <= 1; ++dk) {
          auto range = cells.equal_range(key(ci + di, cj + dj, ck + dk));
          for (auto it = range.first; it != range.second; ++it) {
            const std::size_t b = it->second;
            if (b <= a) continue;
            const auto& t = spheres[b];
            if (s.body_id != 0 && s.body_id == t.body_id) continue;  // members of one rigid clump
            const double d = std::hypot(s.x_m - t.x_m, s.y_m - t.y_m, s.z_m - t.z_m);
            const double overlap = s.radius_m + t.radius_m - d;
            if (overlap > 0) record(overlap, std::min(s.radius_m, t.radius_m), a, b);
          }
        }
    const double base_overlap = s.radius_m - s.z_m;
    if (base_overlap > 0) record(base_overlap, s.radius_m, a, a);
    const double side_overlap = std::hypot(s.x_m, s.y_m) + s.radius_m - cylinder_radius_m;
    if (side_overlap > 0) record(side_overlap, s.radius_m, a, a);
    const double piston_overlap = s.z_m + s.radius_m - piston_z_m;
    if (piston_overlap > 0) record(piston_overlap, s.radius_m, a, a);
  }
  stats.mean_ratio = stats.contacts ? sum_ratio / static_cast<double>(stats.contacts) : 0;
  return stats;
}

}  // namespace graincal
