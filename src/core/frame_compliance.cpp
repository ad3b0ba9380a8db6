#include "core/frame_compliance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "core/error.hpp"

namespace graincal {
namespace {

struct LinearFit {
  double compliance = 0, toe = 0, sse = std::numeric_limits<double>::infinity();
};

// Least squares of x = x0 + c F + t g(F), g(F) = 1 - exp(-F / toe_force) (toe_force = 0: the
// linear frame, t = 0). The offset x0 absorbs the recording's own zero, which is noisy.
LinearFit fit(const std::vector<double>& force, const std::vector<double>& x, double toe_force) {
  const bool toe = toe_force > 0;
  const Eigen::Index k = toe ? 3 : 2;
  Eigen::MatrixXd a(static_cast<Eigen::Index>(force.size()), k);
  Eigen::VectorXd b(static_cast<Eigen::Index>(force.size()));
  for (std::size_t i = 0; i < force.size(); ++i) {
    const auto row = static_cast<Eigen::Index>(i);
    a(row, 0) = 1;
    a(row, 1) = force[i];
    if (toe) a(row, 2) = 1 - std::exp(-force[i] / toe_force);
    b(row) = x[i];
  }
  const Eigen::VectorXd p = a.colPivHouseholderQr().solve(b);
  LinearFit out;
  if (!p.allFinite() || (toe && p(2) < 0)) return out;  // a toe that stiffens the frame is no seating toe
  out.compliance = p(1);
  out.toe = toe ? p(2) : 0;
  out.sse = (a * p - b).squaredNorm();
  return out;
}

// AICc of a least-squares fit with k parameters on n points (Burnham and Anderson 2002).
double aicc(double sse, std::size_t n, int k) {
  const double nn = static_cast<double>(n);
  return nn * std::log(sse / nn) + 2.0 * k + 2.0 * k * (k + 1) / std::max(1.0, nn - k - 1);
}

}  // namespace

double FrameCompliance::travel_m(double force_n) const {
  const double f = std::max(0.0, force_n);
  return compliance_m_per_n * f + (toe_force_n > 0 ? toe_m * (1 - std::exp(-f / toe_force_n)) : 0.0);
}

FrameCompliance fit_blank_test(const Curve& blank, const std::string& file) {
  const auto peak = static_cast<std::size_t>(
      std::max_element(blank.force_n.begin(), blank.force_n.end()) - blank.force_n.begin());
  std::size_t first = 0;
  while (first < peak && !(blank.force_n[first] > 0)) ++first;
  // The travel is counted from the first load, as the specimen's curve is from its preload.
  const double x0 = first > 0 ? blank.displacement_m[first - 1] : blank.displacement_m[first];
  std::vector<double> force, x;
  for (std::size_t i = first; i <= peak; ++i) {
    force.push_back(blank.force_n[i]);
    x.push_back(blank.displacement_m[i] - x0);
  }
  if (force.size() < 10)
    throw ConfigError(fmt::format("{}: not a blank test: {} loading points (at least 10 needed)", file, force.size()));
  const double max_force = force.back();
  FrameCompliance frame;
  frame.max_force_n = max_force;
  const LinearFit linear = fit(force, x, 0);
  // Monotonic: the mean travel of each tenth of the loading points (means, so that the
  // position noise does not count) never falls back by more than 10 % of the whole...
  constexpr std::size_t kBins = 10;
  std::vector<double> bin_force(kBins, 0), bin_x(kBins, 0);
  for (std::size_t b = 0; b < kBins; ++b) {
    const std::size_t lo = b * force.size() / kBins, hi = (b + 1) * force.size() / kBins;
    for (std::size_t i = lo; i < hi; ++i) {
      bin_force[b] += force[i] / static_cast<double>(hi - lo);
      bin_x[b] += x[i] / static_cast<double>(hi - lo);
    }
  }
  const double travel = bin_x.back() - bin_x.front();
  // ...nor by more than three standard errors of a bin mean (a travel small against the noise).
  const double tolerance = std::max(0.1 * std::abs(travel),
                                    3 * std::sqrt(linear.sse / static_cast<double>(force.size()) /
                                                  static_cast<double>(force.size() / kBins)));
  double highest = -std::numeric_limits<double>::infinity();
  for (std::size_t b = 0; b < kBins; ++b) {
    highest = std::max(highest, bin_x[b]);
    if (highest - bin_x[b] > tolerance)
      throw ConfigError(fmt::format("{}: not a blank test: the travel falls by {:.3g} mm while the load rises to {:.4g} N "
                                    "(a blank run only ever compresses the frame)",
                                    file, 1e3 * (highest - bin_x[b]), bin_force[b]));
  }
  LinearFit best_toe;
  double best_toe_force = 0;
  for (double fraction = 1e-3; fraction <= 0.31; fraction *= 1.25) {  // toe forces 0.1 % to 30 % of the peak
    const LinearFit candidate = fit(force, x, fraction * max_force);
    if (candidate.sse < best_toe.sse) {
      best_toe = candidate;
      best_toe_force = fraction * max_force;
    }
  }
  const std::size_t n = force.size();
  frame.with_toe = std::isfinite(best_toe.sse) && best_toe.sse > 0 && linear.sse > 0 &&
                   aicc(best_toe.sse, n, 4) < aicc(linear.sse, n, 2);
  const LinearFit& chosen = frame.with_toe ? best_toe : linear;
  frame.compliance_m_per_n = chosen.compliance;
  frame.toe_m = frame.with_toe ? chosen.toe : 0;
  frame.toe_force_n = frame.with_toe ? best_toe_force : 0;
  frame.rms_residual_m = std::sqrt(chosen.sse / static_cast<double>(n));
  if (!(frame.compliance_m_per_n > 0))
    throw ConfigError(fmt::format("{}: not a blank test: the travel does not grow with the load (compliance {:.3g} m/N)",
                                  file, frame.compliance_m_per_n));
  return frame;
}

Curve subtract_frame(const Curve& test, const FrameCompliance& frame) {
  Curve out = test;
  for (std::size_t i = 0; i < out.size(); ++i) out.displacement_m[i] -= frame.travel_m(out.force_n[i]);
  return out;
}

}  // namespace graincal
