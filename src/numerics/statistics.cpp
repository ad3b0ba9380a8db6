#include "numerics/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>

namespace graincal {

double durbin_watson(const std::vector<double>& e) {
  double num = 0, den = 0;
  for (std::size_t t = 0; t < e.size(); ++t) {
    den += e[t] * e[t];
    if (t > 0) num += (e[t] - e[t - 1]) * (e[t] - e[t - 1]);
  }
  return den > 0 ? num / den : std::numeric_limits<double>::quiet_NaN();
}

namespace {
// ln C(n, k), k <= n.
double log_choose(double n, double k) {
  return std::lgamma(n + 1) - std::lgamma(k + 1) - std::lgamma(n - k + 1);
}

// P(R = r) for n1 items of one kind and n2 of the other in random order
// (Swed & Eisenhart 1943): r = 2s: 2 C(n1-1,s-1) C(n2-1,s-1) / C(n,n1);
// r = 2s+1: [C(n1-1,s-1) C(n2-1,s) + C(n1-1,s) C(n2-1,s-1)] / C(n,n1).
double runs_probability(std::size_t r, std::size_t n1, std::size_t n2) {
  const double a = static_cast<double>(n1) - 1, b = static_cast<double>(n2) - 1;
  const double total = log_choose(static_cast<double>(n1 + n2), static_cast<double>(n1));
  auto term = [&](double i, double j) {
    if (i < 0 || j < 0 || i > a || j > b) return 0.0;
    return std::exp(log_choose(a, i) + log_choose(b, j) - total);
  };
  const double s = static_cast<double>(r / 2);
  if (r % 2 == 0) return 2 * term(s - 1, s - 1);
  return term(s - 1, s) + term(s, s - 1);
}
}  // namespace

RunsTest runs_test(const std::vector<double>& residuals) {
  RunsTest result;
  int previous = 0;
  for (double v : residuals) {
    if (v == 0) continue;
    const int sign = v > 0 ? 1 : -1;
    (sign > 0 ? result.positives : result.negatives)++;
    if (sign != previous) ++result.runs;
    previous = sign;
  }
  if (result.positives == 0 || result.negatives == 0) return result;
  double p = 0;
  for (std::size_t r = 2; r <= result.runs; ++r) p += runs_probability(r, result.positives, result.negatives);
  result.p_value = std::min(1.0, p);
  return result;
}

RunsTest runs_test(const std::vector<double>& residuals, double noise_rho1) {
  RunsTest result = runs_test(residuals);
  if (!(noise_rho1 > 0) || result.positives == 0 || result.negatives == 0) return result;
  const double q = std::acos(std::min(noise_rho1, 1.0)) / std::numbers::pi;
  const auto pairs = static_cast<double>(result.positives + result.negatives - 1);
  const auto changes = static_cast<double>(result.runs - 1);
  result.p_value = q > 0 ? boost::math::cdf(boost::math::binomial_distribution<double>(pairs, q), changes) : 1.0;
  return result;
}

double lag1_autocorrelation(const std::vector<double>& e, const std::vector<std::size_t>& block_starts) {
  double num = 0, den = 0;
  for (std::size_t t = 0; t < e.size(); ++t) {
    den += e[t] * e[t];
    const bool new_block = std::find(block_starts.begin(), block_starts.end(), t) != block_starts.end();
    if (t > 0 && !new_block) num += e[t] * e[t - 1];
  }
  return den > 0 ? num / den : 0;
}

double effective_sample_size(double n, double rho1) { return n * (1 - rho1) / (1 + rho1); }

double aicc(double rss, double n, std::size_t k) {
  const double kk = static_cast<double>(k);
  if (n <= kk + 1) return std::numeric_limits<double>::infinity();
  return n * std::log(rss / n) + 2 * kk + 2 * kk * (kk + 1) / (n - kk - 1);
}

double bic(double rss, double n, std::size_t k) {
  return n * std::log(rss / n) + static_cast<double>(k) * std::log(n);
}

double chi_square_upper_tail(double x, double dof) {
  const double a = dof / 2, z = x / 2;
  if (z <= 0) return 1;
  const double log_prefactor = -z + a * std::log(z) - std::lgamma(a);
  constexpr double kEps = 1e-14;
  constexpr int kMaxIterations = 1000;
  if (z < a + 1) {  // series for the lower P(a, z); Q = 1 - P
    double term = 1 / a, sum = term;
    for (int i = 1; i < kMaxIterations && std::abs(term) > std::abs(sum) * kEps; ++i) {
      term *= z / (a + i);
      sum += term;
    }
    return std::clamp(1 - sum * std::exp(log_prefactor), 0.0, 1.0);
  }
  // Lentz continued fraction for Q(a, z).
  constexpr double kTiny = 1e-300;
  double b = z + 1 - a, c = 1 / kTiny, d = 1 / b, h = d;
  for (int i = 1; i < kMaxIterations; ++i) {
    const double an = -i * (i - a);
    b += 2;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1) < kEps) break;
  }
  return std::clamp(std::exp(log_prefactor) * h, 0.0, 1.0);
}

double f_upper_tail(double x, double dof1, double dof2) {
  if (!(x > 0)) return 1;
  if (!std::isfinite(dof2)) return chi_square_upper_tail(dof1 * x, dof1);
  if (!std::isfinite(x)) return 0;
  return boost::math::cdf(boost::math::complement(boost::math::fisher_f_distribution<double>(dof1, dof2), x));
}

MeanAndDeviation mean_and_deviation(const std::vector<double>& values) {
  const double n = static_cast<double>(values.size());
  MeanAndDeviation out;
  for (double x : values) out.mean += x / n;
  double ss = 0;
  for (double x : values) ss += (x - out.mean) * (x - out.mean);
  out.standard_deviation = values.size() >= 2 ? std::sqrt(ss / (n - 1)) : std::numeric_limits<double>::quiet_NaN();
  return out;
}

double least_squares_slope(const std::vector<double>& x, const std::vector<double>& y, std::size_t first,
                           std::size_t last) {
  if (last <= first || last - first < 2) return std::numeric_limits<double>::quiet_NaN();
  const auto n = static_cast<double>(last - first);
  double mean_x = 0, mean_y = 0;
  for (std::size_t i = first; i < last; ++i) {
    mean_x += x[i] / n;
    mean_y += y[i] / n;
  }
  double sxy = 0, sxx = 0;
  for (std::size_t i = first; i < last; ++i) {
    sxy += (x[i] - mean_x) * (y[i] - mean_y);
    sxx += (x[i] - mean_x) * (x[i] - mean_x);
  }
  return sxx > 0 ? sxy / sxx : std::numeric_limits<double>::quiet_NaN();
}

namespace {

// The difference of the means, its Welch standard error and Satterthwaite's degrees of freedom.
struct WelchDifference {
  double difference = 0, standard_error = 0, dof = 0;
};
WelchDifference welch_difference(const std::vector<double>& a, const std::vector<double>& b) {
  const MeanAndDeviation ma = mean_and_deviation(a), mb = mean_and_deviation(b);
  const double na = static_cast<double>(a.size()), nb = static_cast<double>(b.size());
  const double va = ma.standard_deviation * ma.standard_deviation / na;
  const double vb = mb.standard_deviation * mb.standard_deviation / nb;
  const double dof = va + vb > 0 ? (va + vb) * (va + vb) / (va * va / (na - 1) + vb * vb / (nb - 1)) : 0;
  return {ma.mean - mb.mean, std::sqrt(va + vb), dof};
}

double student_upper_tail(double t, double dof) {
  return boost::math::cdf(boost::math::complement(boost::math::students_t_distribution<double>(dof), t));
}

}  // namespace

double normal_quantile(double probability) { return boost::math::quantile(boost::math::normal_distribution<double>(), probability); }

double welch_t_test_p_value(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() < 2 || b.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  const WelchDifference w = welch_difference(a, b);
  if (!(w.standard_error > 0)) return w.difference == 0 ? 1.0 : 0.0;
  return 2 * student_upper_tail(std::fabs(w.difference) / w.standard_error, w.dof);
}

double welch_equivalence_p_value(const std::vector<double>& a, const std::vector<double>& b, double margin) {
  if (a.size() < 2 || b.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  const WelchDifference w = welch_difference(a, b);
  if (!(w.standard_error > 0)) return std::fabs(w.difference) < margin ? 0.0 : 1.0;
  // H0: d <= -margin (rejected by a large (d + margin) / se) and H0: d >= margin.
  const double lower = student_upper_tail((w.difference + margin) / w.standard_error, w.dof);
  const double upper = student_upper_tail((margin - w.difference) / w.standard_error, w.dof);
  return std::max(lower, upper);
}

double lottery_p_value(const std::vector<double>& lottery, double objective, double draws) {
  std::vector<double> logs;
  for (double f : lottery)
    if (f > 0) logs.push_back(std::log(f));
  if (logs.size() < 3 || !(objective > 0)) return std::numeric_limits<double>::quiet_NaN();
  const double m = static_cast<double>(logs.size());
  const auto [mean, s] = mean_and_deviation(logs);
  if (!(s > 0)) return std::log(objective) <= mean ? 1.0 : 0.0;
  const double t = (std::log(objective) - mean) / (s * std::sqrt(1 + 1 / m));
  const double one = boost::math::cdf(boost::math::students_t_distribution<double>(m - 1), t);
  return 1 - std::pow(1 - one, std::max(1.0, draws));
}

}  // namespace graincal
