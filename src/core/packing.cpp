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

double Packing::surface_m(double cylinder_radius_m) const {
  if (spheres.empty()) return 0;
  const double top = top_m();
  double min_radius = spheres.front().radius_m;
  for (const auto& s : spheres) min_radius = std::min(min_radius, s.radius_m);
  // Slabs of a tenth of the smallest radius; each sphere's exact volume in each slab it cuts:
  // the cap volume between heights a < b of a sphere at z is pi (r^2 (b - a) - ((b-z)^3 - (a-z)^3) / 3).
  const double dz = 0.1 * min_radius;
  const std::size_t slabs = static_cast<std::size_t>(std::ceil(top / dz)) + 1;
  std::vector<double> solid(slabs, 0.0);
  for (const auto& s : spheres) {
    const double r = s.radius_m;
    const auto first = static_cast<std::size_t>(std::max(0.0, std::floor((s.z_m - r) / dz)));
    const auto last = std::min(slabs - 1, static_cast<std::size_t>(std::max(0.0, std::floor((s.z_m + r) / dz))));
    for (std::size_t k = first; k <= last; ++k) {
      const double a = std::max(static_cast<double>(k) * dz, s.z_m - r) - s.z_m;
      const double b = std::min(static_cast<double>(k + 1) * dz, s.z_m + r) - s.z_m;
      if (b > a) solid[k] += std::numbers::pi * (r * r * (b - a) - (b * b * b - a * a * a) / 3);
    }
  }
  const double slab_volume = std::numbers::pi * cylinder_radius_m * cylinder_radius_m * dz;
  std::vector<double> fraction(slabs);
  for (std::size_t k = 0; k < slabs; ++k) fraction[k] = solid[k] / slab_volume;
  const auto from = static_cast<std::size_t>(0.2 * top / dz), to = std::max(from + 1, static_cast<std::size_t>(0.7 * top / dz));
  double bulk = 0;
  for (std::size_t k = from; k < to; ++k) bulk += fraction[k] / static_cast<double>(to - from);
  const double half = 0.5 * bulk;
  // From the top down to the first slab at half the bulk; the crossing interpolated between
  // slab centres.
  for (std::size_t k = slabs - 1; k > 0; --k)
    if (fraction[k - 1] >= half && fraction[k] < half) {
      const double centre = (static_cast<double>(k) - 0.5) * dz;
      return centre + dz * (fraction[k - 1] - half) / (fraction[k - 1] - fraction[k]);
    }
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
