#pragma once
// Engine-independent sensitivity analysis. The simulator is hidden behind a BatchModel, so
// the same code drives LIGGGHTS, the native kernel or an analytic fake. Every method works
// in the unit box [0,1]^k; the caller maps unit coordinates to physical values (linear or
// log) inside the model, so derivatives and elementary effects are per unit-box range.
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace graincal {

// Takes points in [0,1]^k and returns, per point, the same m observables. One call carries
// a whole design so the caller can run the points in parallel and reuse a cache.
using BatchModel =
    std::function<std::vector<std::vector<double>>(const std::vector<std::vector<double>>& unit_points)>;

// [parameter][observable]
using SensitivityTable = std::vector<std::vector<double>>;

// Names for the writers; missing names are written p0, p1, ... and y0, y1, ...
struct SensitivityLabels {
  std::vector<std::string> parameters;
  std::vector<std::string> observables;
};

// ---- One at a time -----------------------------------------------------------------------
struct OatResult {
  std::vector<double> center_unit;
  std::vector<double> center_observables;
  std::vector<double> step_unit;  // per parameter, the half-width actually used
  SensitivityTable derivative;    // d y_j / d u_i
  // d y_j / d u_i / y_j(center): the fractional change of y_j per full bounds range of
  // parameter i. For a log-mapped parameter x = lo (hi/lo)^u, dividing by ln(hi/lo) gives
  // the elasticity d ln y / d ln x. NaN where y_j(center) = 0.
  SensitivityTable relative;
};

// Central differences (y(u + h e_i) - y(u - h e_i)) / 2h, exact for quadratics. Near a face
// of the box h shrinks to the distance to that face so the stencil stays central; a center
// on a face falls back to a one-sided difference of width `step_unit`. 2k + 1 evaluations.
OatResult oat_derivatives(const BatchModel& model, const std::vector<double>& center_unit,
                          double step_unit);

// ---- Morris elementary effects -------------------------------------------------------------
struct MorrisResult {
  std::size_t trajectories = 0;
  std::size_t levels = 0;
  double delta_unit = 0;    // the elementary step, p / (2 (p - 1))
  SensitivityTable mu;      // mean elementary effect (Morris 1991)
  SensitivityTable mu_star; // mean absolute elementary effect (Campolongo et al. 2007)
  SensitivityTable sigma;   // standard deviation of the elementary effects (n - 1)
};

// r random trajectories of k + 1 points on the p-level grid {0, 1/(p-1), ..., 1}, each
// moving one parameter by delta (Morris 1991, Technometrics 33:161). Elementary effects are
// (y(u + delta e_i) - y(u)) / delta, per unit-box range. p must be even and >= 2, r >= 2.
// r (k + 1) evaluations in one batch.
MorrisResult morris(const BatchModel& model, std::size_t k, std::size_t r_trajectories,
                    std::size_t levels, std::uint64_t seed);

// Parameter indices ordered by decreasing mu* for one observable.
std::vector<std::size_t> rank_by_mu_star(const MorrisResult& result, std::size_t observable);

// ---- Sobol indices -------------------------------------------------------------------------
struct ConfidenceInterval {
  double low = 0;
  double high = 0;
};

struct SobolIndices {  // one observable
  double variance = 0;  // of y over the A and B samples
  std::vector<double> first_order;
  std::vector<ConfidenceInterval> first_order_ci;  // bootstrap percentile, 95 %
  std::vector<double> total;
  std::vector<ConfidenceInterval> total_ci;
};

struct SobolResult {
  std::size_t n_base = 0;
  std::size_t n_bootstrap = 0;
  std::size_t evaluations = 0;  // n_base (k + 2)
  std::string sequence;         // "sobol" (digitally shifted) or "mt19937_64"
  std::vector<SobolIndices> per_observable;
};

// Saltelli sampling: base matrices A and B (n_base x k) from one 2k-dimensional sequence and
// A_B^i (A with column i from B), n_base (k + 2) evaluations in one batch. The Sobol
// sequence is used up to k = 10 (the direction-number table), a seeded mt19937_64 beyond.
// First order: Saltelli et al. 2010, Comput. Phys. Commun. 181:259, Table 2 (b);
// total: Jansen 1999, same table (f). Intervals from n_bootstrap resamples of the rows.
// n_base a power of two keeps the Sobol sequence balanced.
SobolResult sobol(const BatchModel& model, std::size_t k, std::size_t n_base, std::uint64_t seed,
                  std::size_t n_bootstrap);

// ---- Grid sweep ----------------------------------------------------------------------------
struct GridSweepResult {
  std::vector<std::vector<double>> unit_points;
  std::vector<std::vector<double>> observables;  // per point
};

// n evenly spaced values 0, 1/(n-1), ..., 1 (n = 1: the center 0.5).
std::vector<double> even_axis(std::size_t n);

// The full-factorial product of the axes (one list of unit values per parameter), the last
// parameter varying fastest.
std::vector<std::vector<double>> full_factorial(const std::vector<std::vector<double>>& axes);

// Evaluates the full-factorial grid of `axes`.
GridSweepResult grid_sweep(const BatchModel& model, const std::vector<std::vector<double>>& axes);

// Evaluates a listed grid of unit points.
GridSweepResult grid_sweep_points(const BatchModel& model, std::vector<std::vector<double>> unit_points);

// ---- Writers -------------------------------------------------------------------------------
nlohmann::json as_json(const OatResult& result, const SensitivityLabels& labels = {});
nlohmann::json as_json(const MorrisResult& result, const SensitivityLabels& labels = {});
nlohmann::json as_json(const SobolResult& result, const SensitivityLabels& labels = {});
nlohmann::json as_json(const GridSweepResult& result, const SensitivityLabels& labels = {});

// Long-format CSV, one row per parameter and observable (grid: one row per point).
void write_csv(std::ostream& out, const OatResult& result, const SensitivityLabels& labels = {});
void write_csv(std::ostream& out, const MorrisResult& result, const SensitivityLabels& labels = {});
void write_csv(std::ostream& out, const SobolResult& result, const SensitivityLabels& labels = {});
void write_csv(std::ostream& out, const GridSweepResult& result, const SensitivityLabels& labels = {});

}  // namespace graincal
