#pragma once
// A load-displacement curve: measured (from an Instron export) or simulated.
// Displacement is piston travel in metres, positive in compression; force in newtons.
#include <string>
#include <vector>

namespace graincal {

struct Curve {
  std::vector<double> time_s;
  std::vector<double> displacement_m;
  std::vector<double> force_n;
  std::size_t size() const { return displacement_m.size(); }
};

// A curve split at its peak force into the loading and unloading branches.
// Displacements are re-zeroed at the point where the force first reaches the preload force,
// the same reference for measurement and simulation.
struct Branches {
  Curve loading;
  Curve unloading;
  double zero_offset_m = 0;  // displacement subtracted (the preload point)
  double peak_force_n = 0;
  double peak_displacement_m = 0;
};

Branches split_branches(const Curve& curve, double preload_force_n);

}  // namespace graincal
