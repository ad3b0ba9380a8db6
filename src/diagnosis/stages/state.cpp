#include "diagnosis/stages/stages.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <fmt/format.h>

#include "diagnosis/observer.hpp"
#include "numerics/statistics.hpp"

namespace graincal::diagnosis {

double reduction(double before, double after) {
  if (!std::isfinite(before) || !std::isfinite(after)) return std::numeric_limits<double>::quiet_NaN();
  return before > 0 ? 1 - after / before : 0;
}

namespace {

// Where a feature lies in the test, for the plain-language verdict.
const char* region_of(const std::string& feature) {
  if (feature == segment::seating) return "the seating/preload segment";
  if (feature == segment::early_loading || feature == segment::late_loading || feature == observable::peak_strain)
    return "the virgin loading branch";
  if (feature == segment::first_unloading || feature == segment::unloading_tail || observable_is_unloading(feature))
    return "the unloading branch";
  if (feature == observable::bulk_density) return "the fill (bulk density)";
  return "the wall/base force balance";
}

}  // namespace

// The region carrying most of the flagged misfit measured against the noise, sum (r/band)^2,
// curve points and observables together, and the observables furthest outside the band.
std::string describe_where(const WhereAnalysis& w, const std::string& subject) {
  std::map<std::string, double> region_z2;
  double total_z2 = 0;
  std::vector<const FeatureStats*> observables;
  for (const auto& f : w.pooled) {
    const double z2 = static_cast<double>(f.n) * f.z_rms * f.z_rms;
    total_z2 += z2;
    if (!f.flagged()) continue;
    region_z2[region_of(f.feature)] += z2;
    if (!f.is_curve) observables.push_back(&f);
  }
  if (region_z2.empty()) return "";
  std::sort(observables.begin(), observables.end(),
            [](const FeatureStats* a, const FeatureStats* b) { return std::abs(a->z_mean) > std::abs(b->z_mean); });
  const auto top = std::max_element(region_z2.begin(), region_z2.end(),
                                    [](const auto& a, const auto& b) { return a.second < b.second; });
  std::string text = fmt::format("{} lies mainly in {} ({:.0f} % of the misfit measured against the packing noise)",
                                 subject, top->first, total_z2 > 0 ? 100 * top->second / total_z2 : 0.0);
  for (std::size_t i = 0; i < std::min<std::size_t>(3, observables.size()); ++i)
    text += fmt::format("{}{} {:+.1f} bands", i ? ", " : "; furthest off: ", observables[i]->feature,
                        observables[i]->z_mean);
  return text;
}

DiagnosisState::DiagnosisState(const DiagnosisModel& m, const TestSet& t, const DiagnosisSettings& s)
    : model(m), measured(t), settings(s), started(std::chrono::steady_clock::now()) {
  result.model_name = model.name();
  result.segments = settings.segments;
}

void DiagnosisState::locate_baseline_gap() {
  result.before = locate_gap(result.baseline.residuals, settings.segments);
  result.gap_before = rms_gap(result.baseline.residuals, kAllResiduals);
  result.where_text = describe_where(result.before, "the gap");
}

void DiagnosisState::score(Candidate& c) const {
  c.gap_after = rms_gap(c.fit.residuals, kAllResiduals);
  c.reduction = reduction(result.gap_before, c.gap_after);
  c.excess_reduction = reduction(excess_before, excess_gap(c.fit.residuals));
}

void DiagnosisState::fit_candidate(Candidate& c, const ParamValues& start) {
  c.fit = fit_model(model, measured, c.effects, start, kAllResiduals, settings);
  finish_fit(c);
}

void DiagnosisState::finish_fit(Candidate& c) {
  c.fitted = true;
  c.k = c.fit.free_parameters.size();
  score(c);
  c.feature_z_rms.clear();
  for (const auto& f : locate_gap(c.fit.residuals, settings.segments).pooled) c.feature_z_rms[f.feature] = f.z_rms;
  ++fits_done;
  if (c.fit.objective < best_objective) {
    best_objective = c.fit.objective;
    best_label = c.label;
  }
  if (!settings.observer) return;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const std::size_t left = fits_planned > fits_done ? fits_planned - fits_done : 0;
  settings.observer->fit_finished({&c, fits_done, fits_planned, best_label, best_objective,
                                   elapsed / static_cast<double>(fits_done + 1) * static_cast<double>(left) / 60});
}

}  // namespace graincal::diagnosis
