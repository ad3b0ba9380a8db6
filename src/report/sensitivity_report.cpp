#include "report/sensitivity_report.hpp"

#include <algorithm>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "analysis/identifiability.hpp"
#include "core/observable_registry.hpp"
#include "report/sensitivity_plots.hpp"

namespace graincal {
namespace fs = std::filesystem;
namespace {

// The columns of `table` ([parameter][observable]) kept by `keep`.
SensitivityTable select(const SensitivityTable& table, const std::vector<std::size_t>& keep) {
  SensitivityTable out;
  for (const auto& row : table) {
    out.emplace_back();
    for (std::size_t j : keep) out.back().push_back(row[j]);
  }
  return out;
}

std::vector<double> select(const std::vector<double>& row, const std::vector<std::size_t>& keep) {
  std::vector<double> out;
  for (std::size_t j : keep) out.push_back(row[j]);
  return out;
}

struct Group {
  std::string name;  // packing | compression
  std::vector<std::size_t> columns;
  SensitivityLabels labels;
};

std::vector<Group> groups_of(const SensitivityReport& r) {
  std::vector<Group> out{{"compression", {}, {r.parameters, {}}}, {"packing", {}, {r.parameters, {}}}};
  for (std::size_t j = 0; j < r.columns.size(); ++j) {
    Group& g = r.columns[j].kind == ObservableKind::packing ? out[1] : out[0];
    g.columns.push_back(j);
    g.labels.observables.push_back(r.columns[j].name);
  }
  out.erase(std::remove_if(out.begin(), out.end(), [](const Group& g) { return g.columns.empty(); }), out.end());
  return out;
}

// The method's result restricted to the columns of one group, for that group's tables.
struct GroupTables {
  std::optional<OatResult> oat;
  std::optional<MorrisResult> morris;
  std::optional<SobolResult> sobol;
  std::optional<GridSweepResult> grid;

  GroupTables(const SensitivityReport& r, const Group& g) {
    if (r.oat) {
      oat = *r.oat;
      oat->center_observables = select(oat->center_observables, g.columns);
      oat->derivative = select(oat->derivative, g.columns);
      oat->relative = select(oat->relative, g.columns);
    }
    if (r.morris) {
      morris = *r.morris;
      morris->mu = select(morris->mu, g.columns);
      morris->mu_star = select(morris->mu_star, g.columns);
      morris->sigma = select(morris->sigma, g.columns);
    }
    if (r.sobol) {
      sobol = *r.sobol;
      sobol->per_observable.clear();
      for (std::size_t c : g.columns) sobol->per_observable.push_back(r.sobol->per_observable[c]);
    }
    if (r.grid) {
      grid = *r.grid;
      for (auto& row : grid->observables) row = select(row, g.columns);
    }
  }
  nlohmann::json json(const SensitivityLabels& labels) const {
    if (oat) return as_json(*oat, labels);
    if (morris) return as_json(*morris, labels);
    if (sobol) return as_json(*sobol, labels);
    if (grid) return as_json(*grid, labels);
    return nullptr;
  }
  void csv(std::ostream& out, const SensitivityLabels& labels) const {
    if (oat) write_csv(out, *oat, labels);
    if (morris) write_csv(out, *morris, labels);
    if (sobol) write_csv(out, *sobol, labels);
    if (grid) write_csv(out, *grid, labels);
  }
};

}  // namespace

nlohmann::json to_json(const SensitivityReport& r) {
  nlohmann::json columns = nlohmann::json::array();
  for (std::size_t j = 0; j < r.columns.size(); ++j) {
    const auto info = find_observable(r.columns[j].observable);
    columns.push_back({{"name", r.columns[j].name},
                       {"observable", r.columns[j].observable},
                       {"kind", to_string(r.columns[j].kind)},
                       {"unit", info ? info->unit : ""},
                       {"definition", info ? info->definition : ""},
                       {"seed_scatter_median_std", r.seed_scatter[j]}});
  }
  nlohmann::json j = {{"method", r.method},
                      {"parameters", r.parameters},
                      {"columns", columns},
                      {"packing_varies_with_parameters", r.packing_varies},
                      {"packing_note", r.packing_varies
                                           ? "numerics.fill.fill_with_reference_material = false: the fill uses the "
                                             "candidate parameters, so packing observables respond to them"
                                           : "the fill uses the reference material: every point compresses the same "
                                             "packing per seed, so packing observables cannot respond to the parameters"},
                      {"simulations_run", r.simulations_run},
                      {"cache_hits", r.cache_hits},
                      {"wall_time_s", r.wall_time_s}};
  for (const auto& g : groups_of(r)) {
    const nlohmann::json table = GroupTables(r, g).json(g.labels);
    if (!table.is_null()) j[g.name] = table;
  }
  if (r.method == "profile") {
    j["identifiability"] = r.identifiability_json;
    nlohmann::json profiles = nlohmann::json::array();
    for (const auto& p : r.profiles) {
      nlohmann::json pj = as_json(p.profile);
      pj["parameter"] = p.parameter;
      pj["grid_physical"] = p.grid_physical;
      pj["lower_95_physical"] = p.lower_physical;
      pj["upper_95_physical"] = p.upper_physical;
      if (const auto test = suggest_extra_test(p.parameter); test && !(p.profile.lower_found && p.profile.upper_found))
        pj["suggested_test"] = *test;
      profiles.push_back(pj);
    }
    j["profiles"] = profiles;
  }
  return j;
}

void write_sensitivity_outputs(const SensitivityReport& r, const fs::path& out_dir) {
  fs::create_directories(out_dir);
  const nlohmann::json j = to_json(r);
  std::ofstream(out_dir / "sensitivity.json") << j.dump(2) << "\n";
  {
    std::ofstream points(out_dir / "points.csv");
    std::vector<std::string> header;
    for (const auto& p : r.parameters) header.push_back(p);
    for (const auto& c : r.columns) header.push_back(c.name), header.push_back(c.name + "_seed_std");
    points << "failed," << fmt::format("{}", fmt::join(header, ",")) << "\n";
    for (const auto& p : r.points) {
      std::vector<double> row = p.physical;
      for (std::size_t c = 0; c < p.mean.size(); ++c) row.push_back(p.mean[c]), row.push_back(p.seed_std[c]);
      points << (p.failed ? 1 : 0) << "," << fmt::format("{}", fmt::join(row, ",")) << "\n";
    }
  }
  for (const auto& g : groups_of(r)) {
    const fs::path stem = out_dir / fmt::format("{}_{}", r.method, g.name);
    if (j.contains(g.name)) std::ofstream(stem.string() + ".json") << j[g.name].dump(2) << "\n";
    if (r.method == "profile") continue;  // its tables are in sensitivity.json and profiles.csv
    std::ofstream csv(stem.string() + ".csv");
    GroupTables(r, g).csv(csv, g.labels);
  }
  if (r.method == "profile") {
    std::ofstream csv(out_dir / "profiles.csv");
    csv << "parameter,unit_value,physical_value,chi2\n";
    for (const auto& p : r.profiles)
      for (std::size_t i = 0; i < p.chi2.size(); ++i)
        csv << fmt::format("{},{},{},{}\n", p.parameter, p.profile.grid[i], p.grid_physical[i], p.chi2[i]);
  }
  plot_sensitivity(r, out_dir / "plots");
}

}  // namespace graincal
