#pragma once
// A packing: sphere centres and radii, as a fill leaves them. Both engines can start from one.
#include <vector>

namespace graincal {

struct Sphere {
  double x_m = 0, y_m = 0, z_m = 0;
  double radius_m = 0;
  double density_kg_m3 = 0;
  long body_id = 0;  // the clump a member sphere belongs to (LIGGGHTS `mol`); 0: a free sphere
};

struct Packing {
  std::vector<Sphere> spheres;
  double total_mass_kg() const;
  double solid_volume_m3() const;
  double top_m() const;  // highest sphere top (z + r)
  // The bed's mean surface in a cylinder of this radius: where the solid fraction of thin
  // horizontal slabs, coming down from the top, first reaches half the bulk solid fraction (the
  // mean over 20-70 % of the top). What a levelled lab bed's height is; the top grain of a
  // poured bed stands a grain or two above it. 0 for an empty packing.
  double surface_m(double cylinder_radius_m) const;
};

// Overlap statistics of a packing inside the oedometer (sphere-sphere, base, side wall and
// piston), as ratios of overlap to the smaller radius involved.
struct OverlapStats {
  double max_ratio = 0;
  double mean_ratio = 0;
  std::size_t contacts = 0;
  std::vector<int> coordination;  // contacts per sphere
};

OverlapStats overlap_stats(const Packing& packing, double cylinder_radius_m, double piston_z_m);

}  // namespace graincal
