#pragma once
// Young's modulus and Poisson's ratio of a triaxial test from its initial slopes, and the two
// micro-macro estimates of seeds/micro_macro_elastic_constants.txt (Table 1) they are set
// against.
#include <cstddef>

#include "core/triaxial.hpp"

namespace graincal {

struct ElasticConstants {
  double youngs_modulus_pa = 0;
  double poisson_ratio = 0;
};

struct InitialSlopes : ElasticConstants {
  std::size_t points = 0;  // samples in the window
  double volumetric_slope = 0;  // d eps_v / d eps_a, eps_v = eps_a + eps_x + eps_y
};

// Least-squares slopes over the samples with axial strain in [window_start_strain, window_strain]
// (absolute; the start leaves out the damping's step when the top wall sets off): E =
// d(sigma_a - sigma_r) / d eps_a with sigma_r the mean lateral stress (held by the servo), and
// nu = (1 - d eps_v / d eps_a) / 2, the isotropic elastic solid's eps_v = (1 - 2 nu) eps_a
// under constant lateral stress. Throws std::runtime_error with fewer than 3 samples in the window.
InitialSlopes initial_slopes(const TriaxialSeries& series, double window_start_strain, double window_strain);

// N contacts of spheres of radius r in V, springs k_n and k_t, branch length 2r, an isotropic
// fabric. Voigt (uniform strain, Liao et al. 1997): E = (4 N r^2 k_n / 3V) (2 k_n + 3 k_t) /
// (4 k_n + k_t), nu = (k_n - k_t) / (4 k_n + k_t). Table 1 prints E without its factor k_n, which
// it must carry to be a stress; the same holds for the best fit.
ElasticConstants voigt_estimate(double contacts, double volume_m3, double radius_m, double kn_n_per_m, double kt_n_per_m);
// Best fit hypothesis (Liao et al. 1997): E = (20 N r^2 k_n / 3V) k_t / (2 k_n + 3 k_t),
// nu = (k_n - k_t) / (2 k_n + 3 k_t).
ElasticConstants best_fit_estimate(double contacts, double volume_m3, double radius_m, double kn_n_per_m, double kt_n_per_m);

}  // namespace graincal
