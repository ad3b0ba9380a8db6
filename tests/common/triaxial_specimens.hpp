#pragma once
// The triaxial tests' specimens: the CI-scale random one, and the simple cubic lattice whose triaxial moduli are known in closed form: n^3 equal spheres
// touching the six walls. Each column of n grains is n - 1 grain springs and 2 wall springs in
// series (all k_n), so under axial load d sigma_a / d eps_a = n^2 k_n Lz0 / ((n + 1) Lx0 Ly0).
// The lateral contacts do not shear, but the lateral stress is force over the current face: as
// Lz shortens, the servo lets each lateral column's force F0 fall by eps_a F0, and the column
// lengthens by (n + 1) eps_a F0 / k_n: nu = (n + 1) F0 / (k_n Lx0) to first order, and the axial
// stress falls by 2 nu p eps_a as the face widens.
#include <cmath>

#include "analysis/micromacro.hpp"
#include "core/triaxial.hpp"

namespace graincal::test_support {

// CI scale: 300 grains of 1 mm at the paper's softer k_n (9 kN/m).
inline TriaxialTest ci_triaxial_test(double stiffness_ratio) {
  TriaxialTest t;
  t.specimen.particle_count = 300;
  t.contact.normal_stiffness_n_per_m = 9e3;
  t.contact.stiffness_ratio = stiffness_ratio;
  return t;
}

// n^3 grains of 1 mm, k_n 1e4 N/m, k_t / k_n 0.5.
inline TriaxialTest lattice_test(int n) {
  TriaxialTest t;
  t.specimen.particle_count = static_cast<std::size_t>(n * n * n);
  t.specimen.radius_spread = 0;
  t.contact.normal_stiffness_n_per_m = 1e4;
  t.contact.stiffness_ratio = 0.5;
  return t;
}

inline TriaxialPacking lattice(const TriaxialTest& t, int n) {
  TriaxialPacking p;
  const double r = t.specimen.mean_radius_m;
  p.side_m = 2 * r * n;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        p.spheres.push_back({-n * r + (2 * i + 1) * r, -n * r + (2 * j + 1) * r, (2 * k + 1) * r, r, 0});
  return p;
}

// The closed form above for the lattice's box at the isotropic state (a cube of this volume).
inline ElasticConstants lattice_constants(const TriaxialTest& t, int n, double isotropic_volume_m3) {
  const double lz0 = std::cbrt(isotropic_volume_m3), lx0 = lz0, ly0 = lz0;
  const double kn = t.contact.normal_stiffness_n_per_m, p = t.protocol.confining_pressure_pa;
  const double column_force_n = p * ly0 * lz0 / (n * n);
  const double nu = (n + 1) * column_force_n / (kn * lx0);
  return {n * n * kn * lz0 / ((n + 1) * lx0 * ly0) - 2 * nu * p, nu};
}

}  // namespace graincal::test_support
