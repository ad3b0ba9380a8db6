#include "analysis/sensitivity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <ostream>
#include <random>
#include <stdexcept>
#include <string>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "numerics/sobol_sequence.hpp"

namespace graincal {
namespace {

using Rows = std::vector<std::vector<double>>;
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// Runs the model and checks that it returned one equally long, non-empty row per point.
Rows evaluate(const BatchModel& model, const Rows& unit_points) {
  Rows outputs = model(unit_points);
  if (outputs.size() != unit_points.size())
    throw std::runtime_error(fmt::format("model returned {} rows for {} points", outputs.size(),
                                         unit_points.size()));
  for (const auto& row : outputs)
    if (row.empty() || row.size() != outputs.front().size())
      throw std::runtime_error("model returned rows of differing or zero length");
  return outputs;
}

SensitivityTable make_table(std::size_t k, std::size_t m, double value = 0) {
  return SensitivityTable(k, std::vector<double>(m, value));
}

double mean(const std::vector<double>& values) {
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

// Sample standard deviation (n - 1 denominator).
double standard_deviation(const std::vector<double>& values) {
  const double m = mean(values);
  double sum = 0;
  for (double v : values) sum += (v - m) * (v - m);
  return std::sqrt(sum / static_cast<double>(values.size() - 1));
}

// Linear-interpolation quantile of a sample (the "type 7" definition of Hyndman and Fan 1996).
double quantile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  const double position = q * static_cast<double>(values.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  const double fraction = position - static_cast<double>(below);
  return values[below] + fraction * (values[above] - values[below]);
}

// ---- Saltelli design -----------------------------------------------------------------------

// Model outputs of the Saltelli design, block-wise: A, B, then A_B^i for i = 0..k-1.
struct SaltelliOutputs {
  std::size_t n = 0, k = 0;
  Rows y;  // (k + 2) n rows
  double a(std::size_t row, std::size_t obs) const { return y[row][obs]; }
  double b(std::size_t row, std::size_t obs) const { return y[n + row][obs]; }
  double ab(std::size_t i, std::size_t row, std::size_t obs) const { return y[(2 + i) * n + row][obs]; }
};

struct SobolEstimate {
  double variance = 0;
  std::vector<double> first, total;
};

// Estimators over the rows `rows` (repeats allowed, for the bootstrap):
// V = variance of f(A) and f(B) together;
// V_i = 1/N sum f(B)_j (f(A_B^i)_j - f(A)_j)        (Saltelli et al. 2010, Table 2 (b));
// V_Ti = 1/(2N) sum (f(A)_j - f(A_B^i)_j)^2          (Jansen 1999; Saltelli 2010 Table 2 (f)).
SobolEstimate estimate(const SaltelliOutputs& out, std::size_t obs, const std::vector<std::size_t>& rows) {
  const auto count = static_cast<double>(rows.size());
  double sum = 0;
  for (std::size_t r : rows) sum += out.a(r, obs) + out.b(r, obs);
  const double center = sum / (2 * count);
  double squares = 0;
  for (std::size_t r : rows) {
    squares += (out.a(r, obs) - center) * (out.a(r, obs) - center);
    squares += (out.b(r, obs) - center) * (out.b(r, obs) - center);
  }
  SobolEstimate e;
  e.variance = squares / (2 * count - 1);
  for (std::size_t i = 0; i < out.k; ++i) {
    double first = 0, total = 0;
    for (std::size_t r : rows) {
      const double difference = out.ab(i, r, obs) - out.a(r, obs);
      first += out.b(r, obs) * difference;
      total += difference * difference;
    }
    e.first.push_back(first / count / e.variance);
    e.total.push_back(total / (2 * count) / e.variance);
  }
  return e;
}

Rows saltelli_base_sample(std::size_t n, std::size_t k, std::uint64_t seed, std::string& sequence) {
  if (2 * k <= sobol_max_dimensions) {
    sequence = "sobol";
    // A seed-dependent, nonzero digital shift (the golden-ratio offset keeps seed 0 shifted).
    return sobol_points(n, 2 * k, seed + 0x9E3779B97F4A7C15ull);
  }
  sequence = "mt19937_64";
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  Rows base(n, std::vector<double>(2 * k));
  for (auto& row : base)
    for (double& u : row) u = uniform(rng);
  return base;
}

// ---- Writers -------------------------------------------------------------------------------

std::string name_of(const std::vector<std::string>& names, std::size_t i, const char* prefix) {
  return i < names.size() ? names[i] : fmt::format("{}{}", prefix, i);
}

std::vector<std::string> names_of(const std::vector<std::string>& names, std::size_t count,
                                  const char* prefix) {
  std::vector<std::string> all;
  for (std::size_t i = 0; i < count; ++i) all.push_back(name_of(names, i, prefix));
  return all;
}

struct NamedTable {
  const char* name;
  const SensitivityTable* table;
};

std::size_t observable_count(const std::vector<NamedTable>& tables) {
  return tables.front().table->empty() ? 0 : tables.front().table->front().size();
}

// The tables with their labels, plus the method's own fields from `fields`.
nlohmann::json tables_json(const std::vector<NamedTable>& tables, const SensitivityLabels& labels,
                           nlohmann::json fields) {
  fields["parameters"] = names_of(labels.parameters, tables.front().table->size(), "p");
  fields["observables"] = names_of(labels.observables, observable_count(tables), "y");
  for (const auto& t : tables) fields[t.name] = *t.table;  // [parameter][observable]
  return fields;
}

void write_tables_csv(std::ostream& out, const std::vector<NamedTable>& tables,
                      const SensitivityLabels& labels) {
  out << "parameter,observable";
  for (const auto& t : tables) out << ',' << t.name;
  out << '\n';
  const std::size_t k = tables.front().table->size();
  for (std::size_t i = 0; i < k; ++i)
    for (std::size_t j = 0; j < observable_count(tables); ++j) {
      out << name_of(labels.parameters, i, "p") << ',' << name_of(labels.observables, j, "y");
      for (const auto& t : tables) out << ',' << fmt::format("{}", (*t.table)[i][j]);
      out << '\n';
    }
}

std::vector<NamedTable> oat_tables(const OatResult& r) {
  return {{"derivative", &r.derivative}, {"relative", &r.relative}};
}

std::vector<NamedTable> morris_tables(const MorrisResult& r) {
  return {{"mu", &r.mu}, {"mu_star", &r.mu_star}, {"sigma", &r.sigma}};
}

// Sobol indices rearranged into [parameter][observable] tables for the shared writers.
struct SobolTables {
  SensitivityTable first, first_low, first_high, total, total_low, total_high;
  explicit SobolTables(const SobolResult& r) {
    const std::size_t m = r.per_observable.size();
    const std::size_t k = m == 0 ? 0 : r.per_observable.front().first_order.size();
    for (auto* t : {&first, &first_low, &first_high, &total, &total_low, &total_high})
      *t = make_table(k, m);
    for (std::size_t j = 0; j < m; ++j)
      for (std::size_t i = 0; i < k; ++i) {
        const SobolIndices& s = r.per_observable[j];
        first[i][j] = s.first_order[i];
        first_low[i][j] = s.first_order_ci[i].low;
        first_high[i][j] = s.first_order_ci[i].high;
        total[i][j] = s.total[i];
        total_low[i][j] = s.total_ci[i].low;
        total_high[i][j] = s.total_ci[i].high;
      }
  }
  std::vector<NamedTable> named() const {
    return {{"first_order", &first}, {"first_order_low", &first_low}, {"first_order_high", &first_high},
            {"total", &total},       {"total_low", &total_low},       {"total_high", &total_high}};
  }
};

}  // namespace

// ---- One at a time -----------------------------------------------------------------------

OatResult oat_derivatives(const BatchModel& model, const std::vector<double>& center_unit,
                          double step_unit) {
  const std::size_t k = center_unit.size();
  if (k == 0) throw std::invalid_argument("oat_derivatives: no parameters");
  if (!(step_unit > 0 && step_unit <= 0.5))
    throw std::invalid_argument("oat_derivatives: step_unit must be in (0, 0.5]");

  OatResult result;
  result.center_unit = center_unit;
  Rows points{center_unit};
  std::vector<double> lower(k), upper(k);
  for (std::size_t i = 0; i < k; ++i) {
    const double u = center_unit[i];
    if (u < 0 || u > 1) throw std::invalid_argument("oat_derivatives: center outside the unit box");
    const double h = std::min({step_unit, u, 1 - u});
    lower[i] = h > 0 ? u - h : std::max(0.0, u - step_unit);
    upper[i] = h > 0 ? u + h : std::min(1.0, u + step_unit);
    result.step_unit.push_back(h > 0 ? h : step_unit);
    for (double value : {lower[i], upper[i]}) {
      points.push_back(center_unit);
      points.back()[i] = value;
    }
  }
  const Rows y = evaluate(model, points);
  result.center_observables = y.front();
  const std::size_t m = y.front().size();
  result.derivative = make_table(k, m);
  result.relative = make_table(k, m);
  for (std::size_t i = 0; i < k; ++i)
    for (std::size_t j = 0; j < m; ++j) {
      const double d = (y[2 + 2 * i][j] - y[1 + 2 * i][j]) / (upper[i] - lower[i]);
      result.derivative[i][j] = d;
      result.relative[i][j] = y[0][j] != 0 ? d / y[0][j] : nan;
    }
  return result;
}

// ---- Morris --------------------------------------------------------------------------------

MorrisResult morris(const BatchModel& model, std::size_t k, std::size_t r_trajectories,
                    std::size_t levels, std::uint64_t seed) {
  if (k == 0) throw std::invalid_argument("morris: no parameters");
  if (r_trajectories < 2) throw std::invalid_argument("morris: need at least 2 trajectories");
  if (levels < 2 || levels % 2 != 0) throw std::invalid_argument("morris: levels must be even and >= 2");

  MorrisResult result;
  result.trajectories = r_trajectories;
  result.levels = levels;
  // Morris 1991: delta = p / (2 (p - 1)) makes every level equally likely to be sampled.
  const double spacing = 1.0 / static_cast<double>(levels - 1);
  const double delta = static_cast<double>(levels) / 2.0 * spacing;
  result.delta_unit = delta;

  // Each trajectory starts from a random base point on the lower half of the grid, then moves
  // each parameter once, in random order and random direction (the B* matrix of Morris 1991).
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> base_level(0, levels / 2 - 1);
  std::bernoulli_distribution upward(0.5);
  Rows points;
  std::vector<std::vector<std::size_t>> orders;
  for (std::size_t t = 0; t < r_trajectories; ++t) {
    std::vector<double> x(k), move(k);
    for (std::size_t i = 0; i < k; ++i) {
      const double base = static_cast<double>(base_level(rng)) * spacing;
      const bool up = upward(rng);
      x[i] = up ? base : base + delta;
      move[i] = up ? delta : -delta;
    }
    std::vector<std::size_t> order(k);
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    points.push_back(x);
    for (std::size_t i : order) {
      x[i] += move[i];
      points.push_back(x);
    }
    orders.push_back(order);
  }

  const Rows y = evaluate(model, points);
  const std::size_t m = y.front().size();
  // effects[i][j][t]
  std::vector<std::vector<std::vector<double>>> effects(k, std::vector<std::vector<double>>(m));
  for (std::size_t t = 0; t < r_trajectories; ++t) {
    const std::size_t start = t * (k + 1);
    for (std::size_t s = 0; s < k; ++s) {
      const std::size_t i = orders[t][s];
      const double du = points[start + s + 1][i] - points[start + s][i];
      for (std::size_t j = 0; j < m; ++j) effects[i][j].push_back((y[start + s + 1][j] - y[start + s][j]) / du);
    }
  }
  result.mu = make_table(k, m);
  result.mu_star = make_table(k, m);
  result.sigma = make_table(k, m);
  for (std::size_t i = 0; i < k; ++i)
    for (std::size_t j = 0; j < m; ++j) {
      std::vector<double> magnitude;
      for (double e : effects[i][j]) magnitude.push_back(std::abs(e));
      result.mu[i][j] = mean(effects[i][j]);
      result.mu_star[i][j] = mean(magnitude);
      result.sigma[i][j] = standard_deviation(effects[i][j]);
    }
  return result;
}

std::vector<std::size_t> rank_by_mu_star(const MorrisResult& result, std::size_t observable) {
  std::vector<std::size_t> order(result.mu_star.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return result.mu_star[a][observable] > result.mu_star[b][observable];
  });
  return order;
}

// ---- Sobol ---------------------------------------------------------------------------------

SobolResult sobol(const BatchModel& model, std::size_t k, std::size_t n_base, std::uint64_t seed,
                  std::size_t n_bootstrap) {
  if (k == 0) throw std::invalid_argument("sobol: no parameters");
  if (n_base < 2) throw std::invalid_argument("sobol: n_base must be at least 2");

  SobolResult result;
  result.n_base = n_base;
  result.n_bootstrap = n_bootstrap;
  const Rows base = saltelli_base_sample(n_base, k, seed, result.sequence);

  // A: the first k columns, B: the last k; A_B^i: A with column i taken from B.
  Rows points((k + 2) * n_base);
  for (std::size_t r = 0; r < n_base; ++r) {
    const std::vector<double> a(base[r].begin(), base[r].begin() + static_cast<std::ptrdiff_t>(k));
    const std::vector<double> b(base[r].begin() + static_cast<std::ptrdiff_t>(k), base[r].end());
    points[r] = a;
    points[n_base + r] = b;
    for (std::size_t i = 0; i < k; ++i) {
      points[(2 + i) * n_base + r] = a;
      points[(2 + i) * n_base + r][i] = b[i];
    }
  }
  const SaltelliOutputs out{n_base, k, evaluate(model, points)};
  result.evaluations = points.size();
  const std::size_t m = out.y.front().size();

  std::vector<std::size_t> all_rows(n_base);
  std::iota(all_rows.begin(), all_rows.end(), 0);
  // replicates[j][i] : bootstrap values of S_i and ST_i for observable j
  std::vector<std::vector<std::vector<double>>> first_replicates(m, std::vector<std::vector<double>>(k));
  auto total_replicates = first_replicates;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, n_base - 1);
  std::vector<std::size_t> rows(n_base);
  for (std::size_t b = 0; b < n_bootstrap; ++b) {
    for (std::size_t& r : rows) r = pick(rng);
    for (std::size_t j = 0; j < m; ++j) {
      const SobolEstimate e = estimate(out, j, rows);
      for (std::size_t i = 0; i < k; ++i) {
        first_replicates[j][i].push_back(e.first[i]);
        total_replicates[j][i].push_back(e.total[i]);
      }
    }
  }

  // Percentile bootstrap interval (Efron and Tibshirani 1993, ch. 13).
  auto interval = [&](const std::vector<double>& replicates) {
    if (replicates.empty()) return ConfidenceInterval{nan, nan};
    return ConfidenceInterval{quantile(replicates, 0.025), quantile(replicates, 0.975)};
  };
  for (std::size_t j = 0; j < m; ++j) {
    const SobolEstimate e = estimate(out, j, all_rows);
    SobolIndices indices;
    indices.variance = e.variance;
    indices.first_order = e.first;
    indices.total = e.total;
    for (std::size_t i = 0; i < k; ++i) {
      indices.first_order_ci.push_back(interval(first_replicates[j][i]));
      indices.total_ci.push_back(interval(total_replicates[j][i]));
    }
    result.per_observable.push_back(std::move(indices));
  }
  return result;
}

// ---- Grid ----------------------------------------------------------------------------------

std::vector<double> even_axis(std::size_t n) {
  if (n == 0) throw std::invalid_argument("even_axis: need at least one value");
  if (n == 1) return {0.5};
  std::vector<double> axis;
  for (std::size_t i = 0; i < n; ++i) axis.push_back(static_cast<double>(i) / static_cast<double>(n - 1));
  return axis;
}

std::vector<std::vector<double>> full_factorial(const std::vector<std::vector<double>>& axes) {
  Rows points{{}};
  for (const auto& axis : axes) {
    if (axis.empty()) throw std::invalid_argument("full_factorial: an axis has no values");
    Rows extended;
    for (const auto& prefix : points)
      for (double value : axis) {
        extended.push_back(prefix);
        extended.back().push_back(value);
      }
    points = std::move(extended);
  }
  return points;
}

GridSweepResult grid_sweep(const BatchModel& model, const std::vector<std::vector<double>>& axes) {
  return grid_sweep_points(model, full_factorial(axes));
}

GridSweepResult grid_sweep_points(const BatchModel& model, std::vector<std::vector<double>> unit_points) {
  if (unit_points.empty()) throw std::invalid_argument("grid_sweep: no points");
  GridSweepResult result;
  result.observables = evaluate(model, unit_points);
  result.unit_points = std::move(unit_points);
  return result;
}

// ---- Writers -------------------------------------------------------------------------------

nlohmann::json as_json(const OatResult& result, const SensitivityLabels& labels) {
  return tables_json(oat_tables(result), labels,
                     {{"method", "oat_central_difference"},
                      {"center_unit", result.center_unit},
                      {"center_observables", result.center_observables},
                      {"step_unit", result.step_unit}});
}

nlohmann::json as_json(const MorrisResult& result, const SensitivityLabels& labels) {
  return tables_json(morris_tables(result), labels,
                     {{"method", "morris"},
                      {"trajectories", result.trajectories},
                      {"levels", result.levels},
                      {"delta_unit", result.delta_unit}});
}

nlohmann::json as_json(const SobolResult& result, const SensitivityLabels& labels) {
  std::vector<double> variance;  // per observable
  for (const auto& s : result.per_observable) variance.push_back(s.variance);
  return tables_json(SobolTables(result).named(), labels,
                     {{"method", "sobol_saltelli2010_jansen"},
                      {"n_base", result.n_base},
                      {"n_bootstrap", result.n_bootstrap},
                      {"evaluations", result.evaluations},
                      {"sequence", result.sequence},
                      {"variance", variance}});
}

nlohmann::json as_json(const GridSweepResult& result, const SensitivityLabels& labels) {
  const std::size_t k = result.unit_points.empty() ? 0 : result.unit_points.front().size();
  const std::size_t m = result.observables.empty() ? 0 : result.observables.front().size();
  return {{"method", "grid_sweep"},
          {"parameters", names_of(labels.parameters, k, "p")},
          {"observables", names_of(labels.observables, m, "y")},
          {"unit_points", result.unit_points},
          {"values", result.observables}};
}

void write_csv(std::ostream& out, const OatResult& result, const SensitivityLabels& labels) {
  write_tables_csv(out, oat_tables(result), labels);
}

void write_csv(std::ostream& out, const MorrisResult& result, const SensitivityLabels& labels) {
  write_tables_csv(out, morris_tables(result), labels);
}

void write_csv(std::ostream& out, const SobolResult& result, const SensitivityLabels& labels) {
  write_tables_csv(out, SobolTables(result).named(), labels);
}

void write_csv(std::ostream& out, const GridSweepResult& result, const SensitivityLabels& labels) {
  const std::size_t k = result.unit_points.empty() ? 0 : result.unit_points.front().size();
  const std::size_t m = result.observables.empty() ? 0 : result.observables.front().size();
  std::vector<std::string> header = names_of(labels.parameters, k, "p");
  for (auto& name : header) name += "_unit";
  for (const auto& name : names_of(labels.observables, m, "y")) header.push_back(name);
  out << fmt::format("{}\n", fmt::join(header, ","));
  for (std::size_t p = 0; p < result.unit_points.size(); ++p)
    out << fmt::format("{},{}\n", fmt::join(result.unit_points[p], ","), fmt::join(result.observables[p], ","));
}

}  // namespace graincal
