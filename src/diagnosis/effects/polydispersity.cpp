// Size polydispersity: relative standard deviation of the particle radius beyond the
// baseline's size distribution. Small grains fill the voids of large ones: a denser packing
// with more contacts per grain.
#include "diagnosis/effects/registry.hpp"

#include <cmath>

#include <fmt/format.h>

namespace graincal::diagnosis {
namespace {

constexpr const char* kSizeSpread = "size_spread";

// Mass-weighted relative standard deviation of the radius.
double relative_spread(const SizeDistribution& d) {
  const double mean = d.mean_radius_m();
  double var = 0, total = 0;
  for (std::size_t i = 0; i < d.radius_m.size(); ++i) {
    var += d.mass_fraction[i] * (d.radius_m[i] - mean) * (d.radius_m[i] - mean);
    total += d.mass_fraction[i];
  }
  return total > 0 && mean > 0 ? std::sqrt(var / total) / mean : 0;
}

class Polydispersity final : public Effect {
 public:
  Polydispersity() {
    name = "polydispersity";
    description = "wider size distribution: denser packing, stiffer bed";
    parameters = {{.name = kSizeSpread, .unit = "1", .lower = 0.0, .upper = 0.5, .log_scale = false,
                   .absent = 0.0, .example = 0.25, .description = "extra relative standard deviation of the radius"}};
    signature = {{observable::bulk_density, Direction::raises},
                 {segment::early_loading, Direction::lowers},
                 {segment::late_loading, Direction::lowers},
                 {observable::peak_strain, Direction::lowers}};
    changes_packing = true;
  }
  // Radii spread about their mass-weighted mean by k = sqrt(1 + (w / s0)^2), s0 the baseline's
  // relative standard deviation: the relative standard deviation becomes sqrt(s0^2 + w^2).
  void apply(Scenario& s, const ParamValues& values) const override {
    const double w = value(values);
    if (w == 0) return;
    const double s0 = relative_spread(s.sizes);
    if (s0 <= 0)
      throw ConfigError("polydispersity: the baseline size distribution has a single radius; it needs two or more classes to widen");
    const double k = std::sqrt(1 + (w / s0) * (w / s0));
    const double mean = s.sizes.mean_radius_m();
    for (double& r : s.sizes.radius_m) {
      r = mean + k * (r - mean);
      if (r <= 0.1 * mean)
        throw ConfigError(fmt::format("polydispersity: size_spread {} makes a radius {:.3g} m, below a tenth of the mean", w, r));
    }
  }
};

}  // namespace

std::unique_ptr<Effect> make_polydispersity_effect() { return std::make_unique<Polydispersity>(); }

}  // namespace graincal::diagnosis
