#pragma once
// Cohesion sub-model: simplified JKR (SJKR), term by term from
// /usr/include/liggghts/cohesion_model_sjkr.h (CohesionModel<COHESION_SJKR>::surfacesIntersect,
// tangential_reduce off, its default): an attraction k A along e_n over each touching contact's
// area A, with k the cohesion energy density. Fn is left as the normal model made it, so the
// Coulomb cap of the tangential model does not see the cohesion.
#include <numbers>

namespace graincal::native {

// Area of the circle where two spheres, centres r apart, intersect:
// A = -pi/4 (r - ri - rj)(r + ri - rj)(r - ri + rj)(r + ri + rj) / r^2.
inline double sjkr_pair_area_m2(double r_m, double ri_m, double rj_m) {
  return -std::numbers::pi / 4 * ((r_m - ri_m - rj_m) * (r_m + ri_m - rj_m) * (r_m - ri_m + rj_m) * (r_m + ri_m + rj_m)) /
         (r_m * r_m);
}

// A sphere and a wall, centre r = ri - delta from it: A = (ri^2 - r^2) pi (area_ratio 1: a
// primitive wall, or a mesh facet the sphere meets alone).
inline double sjkr_wall_area_m2(double ri_m, double overlap_m) {
  const double r = ri_m - overlap_m;
  return (ri_m * ri_m - r * r) * std::numbers::pi;
}

}  // namespace graincal::native
