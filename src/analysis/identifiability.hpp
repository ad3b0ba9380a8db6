#pragma once
// Local (Fisher-information) identifiability of calibrated parameters, and profile likelihood.
// Coordinates are those of the Jacobian: the unit box, or log parameters; the bounds range
// of each parameter in those coordinates sets the scale of "too wide".
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json_fwd.hpp>

#include "numerics/optimizer.hpp"

namespace graincal {

struct IdentifiabilitySettings {
  // Bounds range per parameter in the Jacobian's coordinates; empty: 1 each (unit box).
  // In log coordinates it is ln(hi / lo).
  std::vector<double> bounds_range;
  // A parameter is flagged when its 95 % half-width 1.96 se exceeds this fraction of its
  // range (0.25: the interval spans half the bounds or more).
  double max_half_width_fraction = 0.25;
  // ...or when it carries more than this share of a weak eigen-direction's squared length
  // (0.3: above a uniform split for k >= 4; two traded-off parameters carry 0.5 each).
  double weak_direction_share = 0.3;
  // Eigenvalues below this times the largest count as zero (of Sigma and of F).
  double relative_eigenvalue_cutoff = 1e-10;
};

struct ParameterIdentifiability {
  bool identifiable = true;
  bool wide_interval = false;       // 1.96 se > max_half_width_fraction * range
  bool weak_direction = false;      // dominates a weak eigen-direction of F
  double half_width_95 = 0;         // 1.96 se (infinite when in the null space of F)
  // Share of the raw diagonal J^T Sigma^+ J that the replicate Jacobians attribute to noise
  // in the difference quotient (0 when no replicate Jacobians were given).
  double difference_noise_share = 0;
  std::string reason;               // empty when identifiable
};

struct IdentifiabilityResult {
  Eigen::MatrixXd fisher;           // F = J^T Sigma^+ J (columns shrunk for difference noise), k x k
  Eigen::MatrixXd fisher_noise;     // N, the difference noise (its diagonal is removed from F; zero without replicates)
  Eigen::VectorXd eigenvalues;      // of F, ascending
  Eigen::MatrixXd eigenvectors;     // columns, matching eigenvalues
  double condition_number = 0;      // largest / smallest eigenvalue; inf if singular
  int fisher_rank = 0;
  int covariance_rank = 0;          // of Sigma, as used by the pseudo-inverse
  Eigen::MatrixXd covariance;       // F^+ (pseudo-inverse; the Cramer-Rao bound where F > 0)
  Eigen::MatrixXd correlation;      // NaN for a parameter with infinite variance
  Eigen::VectorXd standard_error;   // infinite for parameters touching the null space of F
  std::vector<bool> weak_directions;  // per eigenvalue: is that direction poorly determined
  std::vector<ParameterIdentifiability> parameters;
};

// J: n residuals x k parameters (derivatives on common packing seeds); Sigma: n x n residual
// covariance (from seed scatter), inverted by eigen-decomposition with small eigenvalues
// dropped, so a rank-deficient Sigma (fewer seeds than residuals) is allowed: residual
// directions without observed scatter carry no information.
IdentifiabilityResult analyse_identifiability(const Eigen::MatrixXd& jacobian,
                                              const Eigen::MatrixXd& residual_covariance,
                                              const IdentifiabilitySettings& settings = {});
// With replicate Jacobians J_s (one per common packing seed or perturbation, mean J): on a
// chaotic bed a difference quotient carries noise of its own, and E[J^T S J] = J_true^T S J_true
// + N with N = sum_s (J_s - J)^T S (J_s - J) / (m (m - 1)), S = Sigma^+ (the variance of a mean
// of m samples). Each column is shrunk so that the diagonal of F loses N_pp (see the .cpp);
// without the correction a parameter that only scrambles the packing looks pinned by a step
// small against its range.
IdentifiabilityResult analyse_identifiability(const Eigen::MatrixXd& jacobian,
                                              const std::vector<Eigen::MatrixXd>& replicate_jacobians,
                                              const Eigen::MatrixXd& residual_covariance,
                                              const IdentifiabilitySettings& settings = {});
// The same with a diagonal Sigma given as the residual variances.
IdentifiabilityResult analyse_identifiability_diagonal(const Eigen::MatrixXd& jacobian,
                                                       const Eigen::VectorXd& residual_variance,
                                                       const IdentifiabilitySettings& settings = {});

// ---- Profile likelihood --------------------------------------------------------------------

// Minimises a function of the other parameters (reduced unit vector) from a start; e.g.
// [&](auto& f, auto& x0) { return minimize(f, x0, settings); }.
using InnerOptimizer =
    std::function<OptimizationResult(const ScalarObjective& reduced_objective, const std::vector<double>& reduced_start)>;

// chi^2(1) 95 % quantile: a likelihood-ratio interval is where chi^2 - min chi^2 <= 3.841.
inline constexpr double chi2_1dof_95 = 3.841458820694124;

struct ProfileLikelihood {
  std::size_t parameter_index = 0;
  std::vector<double> grid;          // unit values of the profiled parameter, ascending
  std::vector<double> chi2;          // profile at each grid value
  std::vector<std::vector<double>> unit_x;  // the full (re-optimised) point at each grid value
  double chi2_min = 0;               // min over the profile and the supplied best point
  double threshold = 0;              // chi2_min + 3.841
  double lower = 0, upper = 0;       // 95 % interval, interpolated crossings
  bool lower_found = false;          // false: no crossing below, lower is the grid start
  bool upper_found = false;
};

// Profiles `chi2_of_unit_x` along parameter `param_index` over `grid` (unit values). With an
// inner optimizer the other parameters are re-optimised at every grid value, warm-started
// from the neighbouring grid value walking outwards from best_unit_x; without one they stay
// at best_unit_x. The interval assumes chi2 is a proper chi-square (residuals weighted by their
// standard deviations): Venzon and Moolgavkar 1988; Raue et al. 2009, Bioinformatics 25:1923.
ProfileLikelihood profile_likelihood(const ScalarObjective& chi2_of_unit_x,
                                     const std::vector<double>& best_unit_x, std::size_t param_index,
                                     std::vector<double> grid, const InnerOptimizer& inner = {});

// The laboratory test that would pin a parameter the oedometer cannot: restitution -> drop
// (bounce) test; rolling friction -> angle of repose; static friction -> shear box or angle of
// repose; shear modulus -> single-grain compression. Accepts names such as "restitution",
// "c_r", "pp.rolling_friction", "mu_s", "shear_modulus_pa", "G". nullopt for others.
std::optional<std::string> suggest_extra_test(const std::string& parameter_name);

nlohmann::json as_json(const IdentifiabilityResult& result, const std::vector<std::string>& parameter_names = {});
nlohmann::json as_json(const ProfileLikelihood& profile);

}  // namespace graincal
