#include "analysis/micromacro.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "numerics/statistics.hpp"

namespace graincal {

InitialSlopes initial_slopes(const TriaxialSeries& s, double window_start_strain, double window_strain) {
  std::size_t first = 0;
  while (first < s.size() && s.axial_strain[first] < window_start_strain) ++first;
  std::size_t last = first;
  while (last + 1 < s.size() && s.axial_strain[last + 1] <= window_strain) ++last;
  if (first >= s.size() || last < first + 2)
    throw std::runtime_error(fmt::format("initial slopes: fewer than 3 samples with axial strain in [{:.3g}, {:.3g}]",
                                         window_start_strain, window_strain));
  std::vector<double> deviator(s.size()), volumetric(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    deviator[i] = s.axial_stress_pa[i] - 0.5 * (s.lateral_stress_x_pa[i] + s.lateral_stress_y_pa[i]);
    volumetric[i] = s.axial_strain[i] + s.lateral_strain_x[i] + s.lateral_strain_y[i];
  }
  InitialSlopes out;
  out.points = last + 1 - first;
  out.youngs_modulus_pa = least_squares_slope(s.axial_strain, deviator, first, last + 1);
  out.volumetric_slope = least_squares_slope(s.axial_strain, volumetric, first, last + 1);
  out.poisson_ratio = 0.5 * (1 - out.volumetric_slope);
  return out;
}

ElasticConstants voigt_estimate(double n, double v, double r, double kn, double kt) {
  const double scale = 4 * n * r * r * kn / (3 * v);
  return {scale * (2 * kn + 3 * kt) / (4 * kn + kt), (kn - kt) / (4 * kn + kt)};
}

ElasticConstants best_fit_estimate(double n, double v, double r, double kn, double kt) {
  const double scale = 20 * n * r * r * kn / (3 * v);
  return {scale * kt / (2 * kn + 3 * kt), (kn - kt) / (2 * kn + 3 * kt)};
}

}  // namespace graincal
