#include "study/engine_diagnosis_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include <fmt/format.h>

#include "core/error.hpp"
#include "diagnosis/effects/registry.hpp"
#include "core/wall_pressure.hpp"
#include "numerics/statistics.hpp"
#include "study/calibration.hpp"
#include "analysis/objective.hpp"

namespace graincal::diagnosis {
namespace {

// Values reach scenarios rounded to 10 significant digits, so that a candidate's start is
// bitwise the baseline optimum and hits its cache entry (docs/decisions/0003-least-squares-and-the-cache-on-dem-noise.md).
double rounded(double v) {
  if (v == 0 || !std::isfinite(v)) return v;
  const double scale = std::pow(10.0, 9 - std::floor(std::log10(std::abs(v))));
  return std::round(v * scale) / scale;
}

double value_of(const ParamValues& values, const std::string& name, double fallback) {
  const auto it = values.find(name);
  return rounded(it == values.end() ? fallback : it->second);
}

TestCurves curves_of(const std::string& name, const Curve& curve, const Scenario& s, double bed_height_m,
                     const EngineModelSettings& settings) {
  const Branches b = split_branches(curve, s.protocol.preload_force_n);
  TestCurves t;
  t.name = name;
  t.bed_height_m = bed_height_m;
  t.piston_area_m2 = std::numbers::pi * s.apparatus.diameter_m * s.apparatus.diameter_m / 4;
  t.zero_force_n = s.protocol.preload_force_n;
  t.loading.force_n = diagnosis_loading_grid(s.protocol, settings.loading_points);
  t.unloading.force_n = diagnosis_unloading_grid(s.protocol, settings.unloading_points);
  // The fit's noise-robust resampling (averages samples near each grid force).
  t.loading.displacement_m = displacement_at_forces(b.loading, t.loading.force_n);
  t.unloading.displacement_m = displacement_at_forces(b.unloading, t.unloading.force_n);
  derive_curve_observables(t);
  return t;
}

// Wall and base readings over the upper loading, and the bulk density of the fill.
void add_simulation_observables(TestCurves& t, const SimulationResult& r, const Scenario& s) {
  // As the lab's instrumented wall and base load cell read them ([[test]]
  // lateral_pressure_ratio, base_to_piston_ratio): one definition for lab and model.
  const double k = lateral_pressure_ratio_loading(r.series, s.apparatus);
  const double base = base_to_piston_ratio_loading(r.series);
  if (std::isfinite(k)) t.observables[observable::lateral_stress_ratio] = k;
  if (std::isfinite(base)) t.observables[observable::base_piston_ratio] = base;
  if (t.bed_height_m > 0) t.observables[observable::bulk_density] = r.particle_mass_kg / (t.piston_area_m2 * t.bed_height_m);
}

// Raises each band of `c` (grid points and observables) to at least the same band of `floor`.
void raise_bands_to(TestCurves& c, const TestCurves& floor) {
  for (auto [branch, lower] : {std::pair{&c.loading, &floor.loading}, std::pair{&c.unloading, &floor.unloading}})
    for (std::size_t i = 0; i < branch->scatter_m.size() && i < lower->scatter_m.size(); ++i)
      branch->scatter_m[i] = std::max(branch->scatter_m[i], lower->scatter_m[i]);
  for (const auto& [obs, band] : floor.observable_scatter)
    if (auto it = c.observable_scatter.find(obs); it != c.observable_scatter.end()) it->second = std::max(it->second, band);
}

// One replicate's curves on the diagnosis grids with its wall and base readings; empty when
// it never reached a grid force (it then counts as failed).
std::optional<TestCurves> replicate_test_curves(const std::string& name, const SimulationResult& r, const Scenario& s,
                                                const EngineModelSettings& settings) {
  try {
    const double h = r.bed_height_after_fill_m > 0 ? r.bed_height_after_fill_m : s.apparatus.fill_height_m;
    TestCurves c = curves_of(name, simulated_curve(r, s.compliance_m_per_n), s, h, settings);
    add_simulation_observables(c, r, s);
    return c;
  } catch (const ConfigError&) {
    return std::nullopt;
  }
}

// The job's first test as `v` changes it (DiagnosisModel::test_variants).
CalibrationJob variant_job(const CalibrationJob& job, const TestVariant& v) {
  CalibrationJob out = job;
  out.tests.resize(std::min<std::size_t>(1, out.tests.size()));
  const double area = v.diameter_factor * v.diameter_factor;
  for (auto& t : out.tests) {
    Scenario& s = t.scenario;
    s.apparatus.diameter_m *= v.diameter_factor;
    s.apparatus.fill_height_m *= v.bed_height_factor;
    for (double* force : {&s.protocol.preload_force_n, &s.protocol.target_force_n, &s.protocol.end_force_n})
      *force *= area;
    if (s.sample_mass_kg > 0) s.sample_mass_kg *= area * v.bed_height_factor;
    // A run's cost grows with its grain count.
    s.numerics.wall_time_limit_s *= std::max(1.0, area * v.bed_height_factor);
  }
  return out;
}

// Raises every entry to at least `fraction` of the entries' RMS: no grid point gets a
// near-zero band by chance.
void floor_at_fraction_of_pooled(std::vector<double>& scatter, double fraction) {
  double pooled = 0;
  for (double s : scatter) pooled += s * s;
  pooled = scatter.empty() ? 0 : std::sqrt(pooled / static_cast<double>(scatter.size()));
  for (double& s : scatter) s = std::max(s, fraction * pooled);
}

// The replicates' displacements at grid point i.
std::vector<double> at_point(const std::vector<const BranchCurve*>& reps, std::size_t i) {
  std::vector<double> out;
  for (const auto* r : reps) out.push_back(r->displacement_m[i]);
  return out;
}

// Mean over replicates point by point, scatter = sample standard deviation (floored).
void average_branch(BranchCurve& out, const std::vector<const BranchCurve*>& reps, double single_band,
                    double floor_fraction) {
  const std::size_t n = out.force_n.size();
  out.displacement_m.assign(n, 0);
  out.scatter_m.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto [mean, deviation] = mean_and_deviation(at_point(reps, i));
    out.displacement_m[i] = mean;
    if (reps.size() >= 2) out.scatter_m[i] = deviation;
  }
  if (reps.size() < 2) {
    out.scatter_m.assign(n, single_band);
    return;
  }
  floor_at_fraction_of_pooled(out.scatter_m, floor_fraction);
}

}  // namespace

void apply_effects(Scenario& s, const ParamValues& values, const std::vector<std::string>& effects) {
  ParamValues at;
  for (const auto& [name, value] : values) at[name] = rounded(value);
  for (const auto& name : effects) find_effect(name).apply(s, at);
}

TestSet measured_test_set(const CalibrationJob& job, const EngineModelSettings& settings) {
  TestSet out;
  for (const auto& test : job.tests) {
    out.push_back(curves_of(test.name, test.measured, test.scenario, test.scenario.apparatus.fill_height_m, settings));
    // Wall readings where the lab measured them; their band is then the model's seed scatter.
    if (test.measured_lateral_pressure_ratio > 0)
      out.back().observables[observable::lateral_stress_ratio] = test.measured_lateral_pressure_ratio;
    if (test.measured_base_to_piston_ratio > 0)
      out.back().observables[observable::base_piston_ratio] = test.measured_base_to_piston_ratio;
    // A weighed sample in a bed of measured height: its bulk density.
    if (test.measured_bulk_density_kg_m3 > 0)
      out.back().observables[observable::bulk_density] = test.measured_bulk_density_kg_m3;
    else if (test.scenario.sample_mass_kg > 0 && out.back().bed_height_m > 0)
      out.back().observables[observable::bulk_density] =
          test.scenario.sample_mass_kg / (out.back().piston_area_m2 * out.back().bed_height_m);
  }
  return out;
}

EngineDiagnosisModel::EngineDiagnosisModel(const CalibrationJob& job, Evaluator& evaluator, EngineModelSettings settings)
    : job_(job), evaluator_(evaluator), settings_(settings) {}

std::string EngineDiagnosisModel::name() const {
  return fmt::format("{} engine, job '{}' ({} test(s) x {} packing seed(s))", evaluator_.engine().name(), job_.name,
                     job_.tests.size(), job_.packing_seeds.size());
}

std::vector<ParamSpec> EngineDiagnosisModel::baseline_parameters() const {
  std::vector<ParamSpec> out;
  for (const auto& p : job_.free) {
    ParamSpec spec;
    spec.name = p.name;
    const std::string& target = p.targets.empty() ? p.name : p.targets.front();
    spec.unit = target_unit(target);
    spec.lower = p.lower;
    spec.upper = p.upper;
    spec.log_scale = p.scale == Scale::log;
    spec.absent = p.start;
    spec.example = p.start;
    spec.description = "baseline: " + target;
    out.push_back(spec);
  }
  return out;
}

ParamValues EngineDiagnosisModel::nominal() const {
  ParamValues v;
  for (const auto& p : job_.free) v[p.name] = p.start;
  return v;
}

bool EngineDiagnosisModel::implements(const std::string& effect_name) const {
  const Effect& effect = find_effect(effect_name);
  if (effect.exact()) return false;  // the diagnosis applies it to the predictions
  const auto needs = effect.required_capabilities();
  return std::all_of(needs.begin(), needs.end(), [&](EngineCapability c) { return evaluator_.engine().supports(c); });
}

std::vector<double> EngineDiagnosisModel::physical_values(const CalibrationJob& job, const ParamValues& values) {
  std::vector<double> physical;
  for (const auto& p : job.free) physical.push_back(value_of(values, p.name, p.start));
  return physical;
}

std::vector<std::vector<Scenario>> EngineDiagnosisModel::scenarios(const ParamValues& values,
                                                                   const std::vector<std::string>& effects) const {
  const ParameterSpace space(job_.free);
  const std::vector<double> physical = physical_values(job_, values);
  const ScenarioAdjust add_effects = [&](Scenario& s) { apply_effects(s, values, effects); };
  std::vector<std::vector<Scenario>> out;
  for (const auto& test : job_.tests) {
    std::vector<Scenario> row;
    for (std::uint32_t seed : job_.packing_seeds)
      row.push_back(replicate_scenario(test.scenario, space, physical, add_effects, seed, 0));
    out.push_back(std::move(row));
  }
  return out;
}

void EngineDiagnosisModel::prefetch(const std::vector<ParamValues>& values,
                                    const std::vector<std::string>& effects) const {
  // Exactly the scenarios replicate_curves' FitProblem::evaluate will ask for.
  std::vector<Scenario> batch;
  for (const auto& v : values) {
    const FitProblem problem(job_, evaluator_, [&](Scenario& s) { apply_effects(s, v, effects); });
    const auto point = problem.scenarios(problem.space().to_unit(physical_values(job_, v)));
    batch.insert(batch.end(), point.begin(), point.end());
  }
  evaluator_.run_all(batch);  // failures are reported again, from the cache, by predict
}

std::vector<std::vector<TestCurves>> EngineDiagnosisModel::replicate_curves(
    const CalibrationJob& job, const ParamValues& values, const std::vector<std::string>& effects) const {
  FitProblem problem(job, evaluator_, [&](Scenario& s) { apply_effects(s, values, effects); });
  const Evaluation e = problem.evaluate({problem.space().to_unit(physical_values(job, values))}).front();
  const auto scen = scenarios(values, effects);
  std::vector<std::vector<TestCurves>> out(job.tests.size());
  for (std::size_t t = 0; t < job.tests.size(); ++t) {
    const Scenario& s = scen[t].front();
    for (const auto& r : e.replicates[t]) {
      if (auto c = replicate_test_curves(job.tests[t].name, r, s, settings_)) out[t].push_back(std::move(*c));
    }
  }
  return out;
}

namespace {

// Point-wise sample standard deviation of the replicates' displacements, as a fraction of
// their mean peak displacement.
std::vector<double> relative_scatter(const std::vector<const BranchCurve*>& reps, double peak) {
  const std::size_t n = reps.front()->size();
  std::vector<double> out(n, 0);
  for (std::size_t i = 0; i < n; ++i) out[i] = mean_and_deviation(at_point(reps, i)).standard_deviation / peak;
  return out;
}

// Only distinct beds count: an engine that ignores the perturbation (the native kernel)
// repeats each seed's run bitwise, and its copies carry no degree of freedom.
std::vector<TestCurves> distinct_beds(const std::vector<TestCurves>& runs) {
  std::vector<TestCurves> out;
  for (const auto& r : runs)
    if (std::none_of(out.begin(), out.end(), [&](const TestCurves& d) {
          return d.loading.displacement_m == r.loading.displacement_m &&
                 d.unloading.displacement_m == r.unloading.displacement_m;
        }))
      out.push_back(r);
  return out;
}

}  // namespace

void EngineDiagnosisModel::measure_noise(const ParamValues& values, int replicates, NoiseSource source) {
  if (replicates < 3) throw ConfigError(fmt::format("noise probe: {} replicates give no usable scatter; use 3 or more", replicates));
  CalibrationJob probe = job_;
  if (source == NoiseSource::perturbations) {
    for (auto& t : probe.tests) t.scenario.numerics.perturbation_replicates = replicates;
  } else {
    // The job's seeds first (their fills are cached), then new ones, one unperturbed run each.
    std::uint32_t next = 1;
    for (std::uint32_t seed : probe.packing_seeds) next = std::max(next, seed + 1);
    while (probe.packing_seeds.size() < static_cast<std::size_t>(replicates)) probe.packing_seeds.push_back(next++);
    for (auto& t : probe.tests) t.scenario.numerics.perturbation_replicates = 1;
  }
  const auto all = replicate_curves(probe, values, {});
  noise_.assign(job_.tests.size(), {});
  for (std::size_t t = 0; t < all.size(); ++t) {
    const std::vector<TestCurves> reps = distinct_beds(all[t]);
    if (reps.size() < 3) continue;  // this test keeps per-prediction bands
    NoiseModel& nm = noise_[t];
    std::vector<const BranchCurve*> load, unload;
    double peak = 0;
    for (const auto& r : reps) {
      load.push_back(&r.loading);
      unload.push_back(&r.unloading);
      peak += std::abs(r.loading.displacement_m.back()) / static_cast<double>(reps.size());
    }
    nm.loading_fraction = relative_scatter(load, peak);
    nm.unloading_fraction = relative_scatter(unload, peak);
    // The same floor as a prediction's own band.
    floor_at_fraction_of_pooled(nm.loading_fraction, settings_.band_floor_of_pooled);
    floor_at_fraction_of_pooled(nm.unloading_fraction, settings_.band_floor_of_pooled);
    for (const auto& [obs, unused] : reps.front().observables) {
      std::vector<double> v;
      for (const auto& r : reps)
        if (auto it = r.observables.find(obs); it != r.observables.end()) v.push_back(it->second);
      if (v.size() < 3) continue;
      const auto [mean, deviation] = mean_and_deviation(v);
      if (mean != 0) nm.observable_fraction[obs] = deviation / std::abs(mean);
      (void)unused;
    }
    nm.dof = static_cast<double>(reps.size() - 1);
    nm.lag1_correlation = replicate_lag1_correlation({load, unload});
  }
  probe_ = probe;
}

void EngineDiagnosisModel::apply_noise_model(TestCurves& c, std::size_t t) const {
  // A measured noise model replaces the few replicates' scatter (see measure_noise).
  if (t >= noise_.size() || !(noise_[t].dof > 0)) return;
  const NoiseModel& nm = noise_[t];
  const double peak = std::abs(c.loading.displacement_m.back());
  c.loading.scatter_m.resize(c.loading.size());
  c.unloading.scatter_m.resize(c.unloading.size());
  for (std::size_t i = 0; i < c.loading.size() && i < nm.loading_fraction.size(); ++i)
    c.loading.scatter_m[i] = nm.loading_fraction[i] * peak;
  for (std::size_t i = 0; i < c.unloading.size() && i < nm.unloading_fraction.size(); ++i)
    c.unloading.scatter_m[i] = nm.unloading_fraction[i] * peak;
  for (const auto& [obs, fraction] : nm.observable_fraction)
    if (c.observables.count(obs)) c.observable_scatter[obs] = fraction * std::abs(c.observables[obs]);
  c.scatter_dof = nm.dof;
  c.scatter_lag1_correlation = nm.lag1_correlation;
}

std::vector<TestSet> EngineDiagnosisModel::packing_lottery(const ParamValues& values) const {
  if (!probe_) return {};
  const auto all = replicate_curves(*probe_, values, {});
  std::vector<std::vector<TestCurves>> beds;
  std::size_t n_beds = std::numeric_limits<std::size_t>::max();
  for (std::size_t t = 0; t < all.size(); ++t) {
    if (!(t < noise_.size() && noise_[t].dof > 0)) return {};  // a test without a measured band
    beds.push_back(distinct_beds(all[t]));
    n_beds = std::min(n_beds, beds.back().size());
  }
  std::vector<TestSet> out(beds.empty() ? 0 : n_beds);
  for (std::size_t b = 0; b < out.size(); ++b)
    for (std::size_t t = 0; t < beds.size(); ++t) {
      out[b].push_back(beds[t][b]);
      apply_noise_model(out[b].back(), t);
    }
  return out;
}

bool EngineDiagnosisModel::refills(const std::string& effect_name) const {
  const Effect& effect = find_effect(effect_name);
  return std::any_of(job_.tests.begin(), job_.tests.end(),
                     [&](const TestCase& t) { return effect.refills(t.scenario.numerics.fill); });
}

TestCurves EngineDiagnosisModel::mean_of_replicates(const std::string& name, const Scenario& s,
                                                    const std::vector<TestCurves>& reps) const {
  TestCurves mean;
  mean.name = name;
  mean.piston_area_m2 = std::numbers::pi * s.apparatus.diameter_m * s.apparatus.diameter_m / 4;
  mean.zero_force_n = s.protocol.preload_force_n;
  mean.loading.force_n = diagnosis_loading_grid(s.protocol, settings_.loading_points);
  mean.unloading.force_n = diagnosis_unloading_grid(s.protocol, settings_.unloading_points);
  if (reps.empty()) {
    // Every replicate failed: predict a bed compressed to nothing (strain 1), a misfit far
    // worse than any simulated curve's, as FitProblem's failure penalty does for the fit.
    ++failed_;
    mean.bed_height_m = s.apparatus.fill_height_m;
    mean.loading.displacement_m.assign(mean.loading.size(), mean.bed_height_m);
    mean.unloading.displacement_m.assign(mean.unloading.size(), mean.bed_height_m);
    mean.loading.scatter_m.assign(mean.loading.size(), 0.015 * mean.bed_height_m);
    mean.unloading.scatter_m.assign(mean.unloading.size(), 0.015 * mean.bed_height_m);
    derive_curve_observables(mean);
    return mean;
  }
  double h = 0;
  for (const auto& r : reps) h += r.bed_height_m / static_cast<double>(reps.size());
  mean.bed_height_m = h;
  std::vector<const BranchCurve*> load, unload;
  for (const auto& r : reps) {
    load.push_back(&r.loading);
    unload.push_back(&r.unloading);
  }
  const double peak = std::abs(reps.front().loading.displacement_m.back());
  const double single = settings_.single_seed_band_fraction * peak;
  average_branch(mean.loading, load, single, settings_.band_floor_of_pooled);
  average_branch(mean.unloading, unload, single, settings_.band_floor_of_pooled);
  derive_curve_observables(mean);
  // Simulation-only observables are averaged; every observable's band is its seed scatter.
  for (const auto& [obs, unused] : reps.front().observables) {
    double sum = 0, ss = 0;
    std::size_t count = 0;
    for (const auto& r : reps)
      if (auto it = r.observables.find(obs); it != r.observables.end()) {
        sum += it->second;
        ++count;
      }
    if (!count) continue;
    const double m = sum / static_cast<double>(count);
    for (const auto& r : reps)
      if (auto it = r.observables.find(obs); it != r.observables.end()) ss += (it->second - m) * (it->second - m);
    if (!mean.observables.count(obs)) mean.observables[obs] = m;
    // One seed: the residual strain (and the hysteresis it sets) scatters by ~15 % between
    // fills of one bed, the rest by ~1.5 % (three LIGGGHTS fills of the 100 mm bed).
    const bool residual_like = obs == observable::residual_strain || obs == observable::hysteresis_area;
    // Two or three replicates can agree by chance (a sample sd below a tenth of the true
    // one has odds of ~8 % for two): then the single-seed fraction is the floor.
    const double single_band = settings_.single_seed_band_fraction * std::abs(mean.observables[obs]);
    mean.observable_scatter[obs] = count >= 2 ? std::max(std::sqrt(ss / static_cast<double>(count - 1)),
                                                         count < 4 ? single_band : 0.0)
                                              : (residual_like ? 10.0 : 1.0) * single_band;
    (void)unused;
  }
  return mean;
}

TestSet EngineDiagnosisModel::predict(const ParamValues& values, const std::vector<std::string>& effects) const {
  ++predictions_;
  const auto all = replicate_curves(job_, values, effects);
  const auto scen = scenarios(values, effects);
  TestSet out;
  for (std::size_t t = 0; t < job_.tests.size(); ++t) {
    out.push_back(mean_of_replicates(job_.tests[t].name, scen[t].front(), all[t]));
    if (!all[t].empty()) apply_noise_model(out.back(), t);
  }
  return out;
}

std::vector<TestVariant> EngineDiagnosisModel::test_variants() const {
  if (job_.tests.empty()) return {};
  // Labs run 100 and 200 mm cylinders (the sunflower study both): the other of the two.
  const double d = job_.tests.front().scenario.apparatus.diameter_m;
  const double factor = d < 0.15 ? 2.0 : 0.5;
  const double h = job_.tests.front().scenario.apparatus.fill_height_m;
  return {{.name = fmt::format("second diameter ({:.0f} mm cylinder, the same bed height and stresses)", factor * d * 1e3),
           .diameter_factor = factor},
          {.name = fmt::format("second bed height ({:.0f} mm bed in the same cylinder)", 0.5 * h * 1e3),
           .bed_height_factor = 0.5}};
}

TestSet EngineDiagnosisModel::predict_variant(const TestVariant& variant, const ParamValues& values,
                                              const std::vector<std::string>& effects) const {
  const CalibrationJob job = variant_job(job_, variant);
  const ParameterSpace space(job.free);
  const ScenarioAdjust add_effects = [&](Scenario& s) { apply_effects(s, values, effects); };
  const std::vector<Scenario> batch = replicate_scenarios(job, space, physical_values(job, values), add_effects);
  const auto outcomes = evaluator_.run_all(batch);
  TestSet out;
  std::size_t k = 0;
  for (std::size_t t = 0; t < job.tests.size(); ++t) {
    const std::size_t runs =
        job.packing_seeds.size() * static_cast<std::size_t>(job.tests[t].scenario.numerics.perturbation_replicates);
    if (runs == 0) throw ConfigError("a variant test needs at least one packing seed");
    std::vector<TestCurves> reps;
    const Scenario& s = batch[k];
    for (std::size_t i = 0; i < runs; ++i, ++k) {
      if (!outcomes[k].result) continue;
      if (auto c = replicate_test_curves(job.tests[t].name, *outcomes[k].result, s, settings_)) reps.push_back(std::move(*c));
    }
    if (reps.empty())
      throw ConfigError(fmt::format("every simulation of test {} in the {} failed", job.tests[t].name, variant.name));
    out.push_back(mean_of_replicates(job.tests[t].name, s, reps));
    // The variant's own few replicates, but never a band below the measured noise of the
    // job's test (as a fraction of the peak travel and of each observable).
    TestCurves floor = out.back();
    apply_noise_model(floor, t);
    raise_bands_to(out.back(), floor);
  }
  return out;
}

}  // namespace graincal::diagnosis
