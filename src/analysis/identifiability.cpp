#include "analysis/identifiability.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace graincal {
namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
// Two-sided 95 % normal quantile: Wald interval u +- 1.96 se.
constexpr double z_95 = 1.959963984540054;
// A parameter whose squared share of the null space of F exceeds this (rounding of the
// eigenvectors is ~1e-16 times the condition number) has no finite variance.
constexpr double null_share_tolerance = 1e-10;

// Eigen-decomposition of a symmetric matrix with the eigenvalues at or below
// cutoff * largest treated as zero.
struct SymmetricEigen {
  Eigen::VectorXd values;   // ascending
  Eigen::MatrixXd vectors;  // columns
  double threshold = 0;
  int rank = 0;
  SymmetricEigen(const Eigen::MatrixXd& m, double relative_cutoff) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(0.5 * (m + m.transpose()));
    if (solver.info() != Eigen::Success) throw std::runtime_error("eigen-decomposition failed");
    values = solver.eigenvalues();
    vectors = solver.eigenvectors();
    threshold = relative_cutoff * std::max(values.maxCoeff(), 0.0);
    for (Eigen::Index i = 0; i < values.size(); ++i) rank += nonzero(i) ? 1 : 0;
  }
  bool nonzero(Eigen::Index i) const { return values(i) > threshold && values(i) > 0; }
  // Moore-Penrose pseudo-inverse: sum over nonzero eigenvalues of v v^T / lambda.
  Eigen::MatrixXd pseudo_inverse() const {
    Eigen::MatrixXd inverse = Eigen::MatrixXd::Zero(values.size(), values.size());
    for (Eigen::Index i = 0; i < values.size(); ++i)
      if (nonzero(i)) inverse += vectors.col(i) * vectors.col(i).transpose() / values(i);
    return inverse;
  }
};

std::vector<std::vector<double>> rows_of(const Eigen::MatrixXd& m) {
  std::vector<std::vector<double>> rows(static_cast<std::size_t>(m.rows()));
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) rows[static_cast<std::size_t>(i)].push_back(m(i, j));
  return rows;
}

std::vector<double> values_of(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

std::vector<double> with_value(std::vector<double> reduced, std::size_t index, double value) {
  reduced.insert(reduced.begin() + static_cast<std::ptrdiff_t>(index), value);
  return reduced;
}

std::vector<double> without(std::vector<double> x, std::size_t index) {
  x.erase(x.begin() + static_cast<std::ptrdiff_t>(index));
  return x;
}

// Linear interpolation of where the profile crosses `threshold` between two grid values.
double crossing(double g0, double c0, double g1, double c1, double threshold) {
  return g0 + (threshold - c0) * (g1 - g0) / (c1 - c0);
}

}  // namespace

IdentifiabilityResult analyse_identifiability(const Eigen::MatrixXd& jacobian,
                                              const Eigen::MatrixXd& residual_covariance,
                                              const IdentifiabilitySettings& settings) {
  return analyse_identifiability(jacobian, {}, residual_covariance, settings);
}

IdentifiabilityResult analyse_identifiability(const Eigen::MatrixXd& jacobian,
                                              const std::vector<Eigen::MatrixXd>& replicate_jacobians,
                                              const Eigen::MatrixXd& residual_covariance,
                                              const IdentifiabilitySettings& settings) {
  const Eigen::Index n = jacobian.rows(), k = jacobian.cols();
  if (k == 0 || n == 0) throw std::invalid_argument("identifiability: empty Jacobian");
  if (residual_covariance.rows() != n || residual_covariance.cols() != n)
    throw std::invalid_argument(fmt::format("identifiability: Sigma must be {0} x {0}", n));
  std::vector<double> range = settings.bounds_range;
  if (range.empty()) range.assign(static_cast<std::size_t>(k), 1.0);
  if (range.size() != static_cast<std::size_t>(k))
    throw std::invalid_argument("identifiability: one bounds range per parameter");

  IdentifiabilityResult r;
  const SymmetricEigen sigma(residual_covariance, settings.relative_eigenvalue_cutoff);
  r.covariance_rank = sigma.rank;
  // Fisher information of Gaussian residuals with covariance Sigma (e.g. Bard 1974,
  // Nonlinear Parameter Estimation, sec. 7-5): F = J^T Sigma^-1 J.
  const Eigen::MatrixXd sigma_inverse = sigma.pseudo_inverse();
  const Eigen::MatrixXd raw_fisher = jacobian.transpose() * sigma_inverse * jacobian;
  r.fisher_noise = Eigen::MatrixXd::Zero(k, k);
  const auto m = static_cast<double>(replicate_jacobians.size());
  if (replicate_jacobians.size() > 1) {
    for (const auto& js : replicate_jacobians) {
      if (js.rows() != n || js.cols() != k)
        throw std::invalid_argument(fmt::format("identifiability: each replicate Jacobian must be {} x {}", n, k));
      const Eigen::MatrixXd d = js - jacobian;
      r.fisher_noise += d.transpose() * sigma_inverse * d / (m * (m - 1));
    }
    r.fisher_noise = 0.5 * (r.fisher_noise + r.fisher_noise.transpose());
  }
  // Each column's difference comes from runs of its own, so the noise parts of two columns
  // are independent and N is diagonal in expectation: shrink each column of J by
  // sqrt(1 - N_pp / raw_pp), which leaves the diagonal of F unbiased and F positive
  // semi-definite, and sends a column that is all noise to exactly zero (a null direction
  // along that parameter alone, not mixed into the others).
  Eigen::VectorXd shrink = Eigen::VectorXd::Ones(k);
  for (Eigen::Index p = 0; p < k; ++p)
    if (raw_fisher(p, p) > 0) shrink(p) = std::sqrt(std::max(0.0, 1.0 - r.fisher_noise(p, p) / raw_fisher(p, p)));
  r.fisher = shrink.asDiagonal() * raw_fisher * shrink.asDiagonal();
  r.fisher = 0.5 * (r.fisher + r.fisher.transpose());
  const SymmetricEigen f(r.fisher, settings.relative_eigenvalue_cutoff);
  r.eigenvalues = f.values;
  r.eigenvectors = f.vectors;
  r.fisher_rank = f.rank;
  r.condition_number = f.nonzero(0) ? f.values(k - 1) / f.values(0) : infinity;
  // Cramer-Rao: the covariance of an unbiased estimate is at least F^-1.
  r.covariance = f.pseudo_inverse();

  r.standard_error.resize(k);
  for (Eigen::Index i = 0; i < k; ++i) {
    double null_share = 0;
    for (Eigen::Index j = 0; j < k; ++j)
      if (!f.nonzero(j)) null_share += f.vectors(i, j) * f.vectors(i, j);
    r.standard_error(i) = null_share > null_share_tolerance ? infinity : std::sqrt(r.covariance(i, i));
  }
  r.correlation.resize(k, k);
  for (Eigen::Index i = 0; i < k; ++i)
    for (Eigen::Index j = 0; j < k; ++j) {
      const double scale = r.standard_error(i) * r.standard_error(j);
      r.correlation(i, j) = std::isfinite(scale) && scale > 0 ? r.covariance(i, j) / scale : nan;
    }

  // A direction is weak when it is in the null space, or when its own 95 % half-width
  // 1.96 / sqrt(lambda) exceeds the fraction of the bounds range measured along it.
  for (Eigen::Index j = 0; j < k; ++j) {
    double range_along = 0;
    for (Eigen::Index i = 0; i < k; ++i) {
      const double ri = range[static_cast<std::size_t>(i)];
      range_along += f.vectors(i, j) * f.vectors(i, j) * ri * ri;
    }
    r.weak_directions.push_back(!f.nonzero(j) || z_95 / std::sqrt(f.values(j)) >
                                                     settings.max_half_width_fraction * std::sqrt(range_along));
  }

  for (Eigen::Index i = 0; i < k; ++i) {
    ParameterIdentifiability p;
    p.half_width_95 = z_95 * r.standard_error(i);
    if (raw_fisher(i, i) > 0) p.difference_noise_share = std::min(1.0, r.fisher_noise(i, i) / raw_fisher(i, i));
    p.wide_interval = p.half_width_95 > settings.max_half_width_fraction * range[static_cast<std::size_t>(i)];
    for (Eigen::Index j = 0; j < k; ++j)
      if (r.weak_directions[static_cast<std::size_t>(j)] &&
          f.vectors(i, j) * f.vectors(i, j) > settings.weak_direction_share)
        p.weak_direction = true;
    p.identifiable = !p.wide_interval && !p.weak_direction;
    if (p.wide_interval)
      p.reason = fmt::format("95% half-width {:.3g} exceeds {:.3g} of the bounds range", p.half_width_95,
                             settings.max_half_width_fraction);
    if (p.weak_direction)
      p.reason += fmt::format("{}dominates a poorly determined eigen-direction of the Fisher information",
                              p.reason.empty() ? "" : "; ");
    if (!p.identifiable && p.difference_noise_share > 0.5)
      p.reason += fmt::format("; {:.0f}% of its finite-difference response is packing noise",
                              100 * p.difference_noise_share);
    r.parameters.push_back(std::move(p));
  }
  return r;
}

IdentifiabilityResult analyse_identifiability_diagonal(const Eigen::MatrixXd& jacobian,
                                                       const Eigen::VectorXd& residual_variance,
                                                       const IdentifiabilitySettings& settings) {
  return analyse_identifiability(jacobian, Eigen::MatrixXd(residual_variance.asDiagonal()), settings);
}

ProfileLikelihood profile_likelihood(const ScalarObjective& chi2_of_unit_x,
                                     const std::vector<double>& best_unit_x, std::size_t param_index,
                                     std::vector<double> grid, const InnerOptimizer& inner) {
  if (param_index >= best_unit_x.size()) throw std::invalid_argument("profile_likelihood: no such parameter");
  if (grid.empty()) throw std::invalid_argument("profile_likelihood: empty grid");
  // The best point is a profile point too: without it a coarse grid that straddles a sharp
  // optimum puts the interval around the best grid value, which may exclude the optimum.
  const double best_value = best_unit_x[param_index];
  if (std::none_of(grid.begin(), grid.end(), [&](double g) { return std::abs(g - best_value) < 1e-9; }))
    grid.push_back(best_value);
  std::sort(grid.begin(), grid.end());

  ProfileLikelihood p;
  p.parameter_index = param_index;
  p.grid = grid;
  p.chi2.assign(grid.size(), 0);
  p.unit_x.assign(grid.size(), {});
  const bool reoptimise = inner && best_unit_x.size() > 1;

  // Evaluates one grid value from a start for the other parameters; returns their optimum.
  auto profile_at = [&](std::size_t g, const std::vector<double>& reduced_start) {
    const double value = grid[g];
    if (!reoptimise) {
      p.unit_x[g] = with_value(reduced_start, param_index, value);
      p.chi2[g] = chi2_of_unit_x(p.unit_x[g]);
      return reduced_start;
    }
    const ScalarObjective reduced = [&](const std::vector<double>& z) {
      return chi2_of_unit_x(with_value(z, param_index, value));
    };
    const OptimizationResult best = inner(reduced, reduced_start);
    p.unit_x[g] = with_value(best.best_unit_x, param_index, value);
    p.chi2[g] = best.best_objective;
    return best.best_unit_x;
  };

  // Walk outwards from the grid value nearest the best point, warm-starting each step.
  const auto nearest = static_cast<std::size_t>(
      std::min_element(grid.begin(), grid.end(),
                       [&](double a, double b) {
                         return std::abs(a - best_unit_x[param_index]) < std::abs(b - best_unit_x[param_index]);
                       }) -
      grid.begin());
  const std::vector<double> best_reduced = without(best_unit_x, param_index);
  std::vector<double> start = best_reduced;
  for (std::size_t g = nearest; g < grid.size(); ++g) start = profile_at(g, start);
  start = best_reduced;
  for (std::size_t g = nearest; g-- > 0;) start = profile_at(g, start);

  const auto m = static_cast<std::size_t>(std::min_element(p.chi2.begin(), p.chi2.end()) - p.chi2.begin());
  p.chi2_min = std::min(p.chi2[m], chi2_of_unit_x(best_unit_x));
  p.threshold = p.chi2_min + chi2_1dof_95;
  p.lower = p.upper = grid[m];
  if (p.chi2[m] > p.threshold) return p;  // the grid misses the confidence region entirely
  p.lower = grid.front();
  for (std::size_t g = m; g > 0; --g)
    if (p.chi2[g - 1] > p.threshold) {
      p.lower = crossing(grid[g - 1], p.chi2[g - 1], grid[g], p.chi2[g], p.threshold);
      p.lower_found = true;
      break;
    }
  p.upper = grid.back();
  for (std::size_t g = m; g + 1 < grid.size(); ++g)
    if (p.chi2[g + 1] > p.threshold) {
      p.upper = crossing(grid[g], p.chi2[g], grid[g + 1], p.chi2[g + 1], p.threshold);
      p.upper_found = true;
      break;
    }
  return p;
}

std::optional<std::string> suggest_extra_test(const std::string& parameter_name) {
  std::string name = parameter_name.substr(parameter_name.find_last_of('.') + 1);
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::tolower(c); });
  auto has = [&](const char* part) { return name.find(part) != std::string::npos; };
  auto is = [&](std::initializer_list<const char*> names) {
    return std::any_of(names.begin(), names.end(), [&](const char* n) { return name == n; });
  };
  if (has("restitution") || is({"c_r", "cr", "e_n", "cor"}))
    return "drop test: a single grain dropped onto a plate; c_r = sqrt(rebound height / drop height)";
  if (has("rolling") || is({"mu_r", "mur"}))
    return "angle of repose test (heap or draw-down), governed by rolling resistance";
  if (has("friction") || is({"mu_s", "mus", "mu"}))
    return "direct shear box test (or angle of repose)";
  if (has("shear_modulus") || has("young") || is({"g", "g_pa"}))
    return "single-grain compression test between plates (Hertz fit of force against deformation)";
  return std::nullopt;
}

nlohmann::json as_json(const IdentifiabilityResult& result, const std::vector<std::string>& parameter_names) {
  nlohmann::json parameters = nlohmann::json::array();
  for (std::size_t i = 0; i < result.parameters.size(); ++i) {
    const auto& p = result.parameters[i];
    const std::string name = i < parameter_names.size() ? parameter_names[i] : fmt::format("p{}", i);
    nlohmann::json entry = {{"name", name},
                            {"identifiable", p.identifiable},
                            {"wide_interval", p.wide_interval},
                            {"weak_direction", p.weak_direction},
                            {"standard_error", result.standard_error(static_cast<Eigen::Index>(i))},
                            {"half_width_95", p.half_width_95},
                            {"difference_noise_share", p.difference_noise_share},
                            {"reason", p.reason}};
    if (!p.identifiable)
      if (const auto test = suggest_extra_test(name)) entry["suggested_test"] = *test;
    parameters.push_back(entry);
  }
  return {{"fisher", rows_of(result.fisher)},
          {"fisher_difference_noise", rows_of(result.fisher_noise)},
          {"eigenvalues", values_of(result.eigenvalues)},
          {"eigenvectors", rows_of(result.eigenvectors)},
          {"condition_number", result.condition_number},
          {"fisher_rank", result.fisher_rank},
          {"covariance_rank", result.covariance_rank},
          {"covariance", rows_of(result.covariance)},
          {"correlation", rows_of(result.correlation)},
          {"weak_directions", result.weak_directions},
          {"parameters", parameters}};
}

nlohmann::json as_json(const ProfileLikelihood& profile) {
  return {{"parameter_index", profile.parameter_index},
          {"grid", profile.grid},
          {"chi2", profile.chi2},
          {"unit_x", profile.unit_x},
          {"chi2_min", profile.chi2_min},
          {"threshold", profile.threshold},
          {"lower", profile.lower},
          {"upper", profile.upper},
          {"lower_found", profile.lower_found},
          {"upper_found", profile.upper_found}};
}

}  // namespace graincal
