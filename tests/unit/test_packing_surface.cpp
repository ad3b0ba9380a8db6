// Packing::surface_m, the mean surface of a bed, against layers of spheres whose solid-fraction
// profile is known in closed form.
#include <gtest/gtest.h>

#include <cmath>

#include "core/packing.hpp"

using namespace graincal;

namespace {

// n square layers of spheres of radius r touching, centres at z = r, 3r, ..., inside a cylinder
// of radius R (only the centres within R - r).
Packing square_layers(int n, double r, double cylinder_radius_m) {
  Packing p;
  for (int layer = 0; layer < n; ++layer)
    for (double x = -cylinder_radius_m; x <= cylinder_radius_m; x += 2 * r)
      for (double y = -cylinder_radius_m; y <= cylinder_radius_m; y += 2 * r)
        if (std::hypot(x, y) <= cylinder_radius_m - r) p.spheres.push_back({x, y, (2 * layer + 1) * r, r, 759});
  return p;
}

}  // namespace

// Within one layer the solid fraction is phi_max (1 - u^2), u = (z - z_layer) / r, whose mean
// over the layer (the bulk) is 2/3 phi_max; half of it is reached at u = sqrt(2/3). So the
// surface lies (1 - sqrt(2/3)) r = 0.184 r below the top of the spheres.
TEST(PackingSurface, LayeredBedAgreesWithTheClosedForm) {
  const double r = 0.004, R = 0.05;
  const Packing bed = square_layers(10, r, R);
  const double expected = bed.top_m() - (1 - std::sqrt(2.0 / 3.0)) * r;
  // Slabs of r / 10 and a linear interpolation between slab centres of a parabola: within 1 % of r.
  EXPECT_NEAR(bed.surface_m(R), expected, 0.01 * r);
}

// One grain on top of the bed (a few of them standing proud is what a pour leaves) moves the
// top by a diameter, the surface by no more than 1 % of a radius (the bulk is averaged over a
// band set by the top, which now cuts the layers at another phase: measured 0.5 %).
TEST(PackingSurface, AGrainStandingProudDoesNotMoveTheSurface) {
  const double r = 0.004, R = 0.05;
  Packing bed = square_layers(10, r, R);
  const double surface = bed.surface_m(R);
  bed.spheres.push_back({0, 0, bed.top_m() + r, r, 759});
  EXPECT_NEAR(bed.top_m() - surface, 2 * r + (1 - std::sqrt(2.0 / 3.0)) * r, 0.01 * r);
  EXPECT_NEAR(bed.surface_m(R), surface, 0.01 * r);
  EXPECT_EQ(Packing{}.surface_m(R), 0);
}
