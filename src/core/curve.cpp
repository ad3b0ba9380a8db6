#include "core/curve.hpp"

#include <algorithm>

namespace graincal {

Branches split_branches(const Curve& curve, double preload_force_n) {
  Branches b;
  if (curve.size() == 0) return b;
  std::size_t peak = 0;
  for (std::size_t k = 1; k < curve.size(); ++k)
    if (curve.force_n[k] > curve.force_n[peak]) peak = k;
  // The zero is where the force first reaches the preload, interpolated between samples.
  std::size_t first = 0;
  while (first < peak && curve.force_n[first] < preload_force_n) ++first;
  double zero = curve.displacement_m[first];
  if (first > 0 && curve.force_n[first] > curve.force_n[first - 1]) {
    const double f0 = curve.force_n[first - 1], f1 = curve.force_n[first];
    const double w = (preload_force_n - f0) / (f1 - f0);
    zero = curve.displacement_m[first - 1] + w * (curve.displacement_m[first] - curve.displacement_m[first - 1]);
  }
  b.zero_offset_m = zero;
  b.peak_force_n = curve.force_n[peak];
  b.peak_displacement_m = curve.displacement_m[peak] - zero;
  const auto append = [&](Curve& out, std::size_t k) {
    if (!curve.time_s.empty()) out.time_s.push_back(curve.time_s[k]);
    out.displacement_m.push_back(curve.displacement_m[k] - zero);
    out.force_n.push_back(curve.force_n[k]);
  };
  for (std::size_t k = first; k <= peak; ++k) append(b.loading, k);
  for (std::size_t k = peak; k < curve.size(); ++k) append(b.unloading, k);
  return b;
}

}  // namespace graincal
