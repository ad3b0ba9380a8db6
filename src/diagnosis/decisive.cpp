#include "diagnosis/decisive.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.hpp"
#include "diagnosis/diagnosis.hpp"
#include "diagnosis/effects/registry.hpp"

namespace graincal::diagnosis {
namespace {

// The instruments an oedometer can carry beside the piston's load cell, and what they read.
struct Instrument {
  const char* test;
  const char* observable;
};
constexpr Instrument kInstruments[] = {{"base load cell", observable::base_piston_ratio},
                                       {"wall pressure cell", observable::lateral_stress_ratio}};

// The curve observables a variant test is compared on, with their SI units.
struct CurveReading {
  const char* observable;
  const char* unit;
};
constexpr CurveReading kVariantReadings[] = {
    {observable::peak_strain, ""}, {observable::residual_strain, ""}, {observable::unloading_modulus, "Pa"}};

ExtraTestPrediction named(const std::string& test, const std::string& reading, const std::string& unit) {
  ExtraTestPrediction p;
  p.test = test;
  p.reading = reading;
  p.unit = unit;
  return p;
}

double observable_or_nan(const TestCurves& t, const std::string& name, bool scatter) {
  const auto& map = scatter ? t.observable_scatter : t.observables;
  const auto it = map.find(name);
  return it == map.end() ? std::numeric_limits<double>::quiet_NaN() : it->second;
}

// Keeps in `best` whichever of the two separates the contenders more (an unknown band loses).
void keep_more_separating(ExtraTestPrediction& best, ExtraTestPrediction candidate) {
  if (!(candidate.band > 0) || !std::isfinite(candidate.value_a) || !std::isfinite(candidate.value_b)) return;
  candidate.separation = std::abs(candidate.value_a - candidate.value_b) / candidate.band;
  if (!std::isfinite(best.value_a) || candidate.separation > best.separation) best = std::move(candidate);
}

// One specimen's band: the larger of the two predictions' (either could be the true model).
double band_of(double band_a, double band_b) { return std::max(band_a, band_b); }

ExtraTestPrediction compare_observable(const std::string& test, const std::string& observable_name,
                                       const std::string& unit, const TestSet& a, const TestSet& b) {
  ExtraTestPrediction out = named(test, observable_name, unit);
  for (std::size_t t = 0; t < a.size() && t < b.size(); ++t) {
    ExtraTestPrediction p = out;
    p.on_test = a[t].name;
    p.value_a = observable_or_nan(a[t], observable_name, false);
    p.value_b = observable_or_nan(b[t], observable_name, false);
    p.band = band_of(observable_or_nan(a[t], observable_name, true), observable_or_nan(b[t], observable_name, true));
    keep_more_separating(out, std::move(p));
  }
  if (!std::isfinite(out.value_a)) out.not_available = "the model predicts no noise band for it";
  return out;
}

// The frame's travel at the peak force in a blank run: the exact effects (which act on the
// recorded travel, not on the grains) applied to an empty cylinder's curve, zero travel.
double blank_travel(const TestCurves& shape, const Contender& c) {
  TestCurves blank = shape;
  for (auto* branch : {&blank.loading, &blank.unloading}) branch->displacement_m.assign(branch->size(), 0.0);
  for (const auto& name : c.effects)
    if (const Effect& e = find_effect(name); e.exact()) e.transform(blank, c.values);
  return blank.loading.displacement_m.empty() ? 0.0 : blank.loading.displacement_m.back();
}

ExtraTestPrediction blank_test(const Contender& a, const Contender& b, const TestSet& pa, const TestSet& pb,
                               const DiagnosisSettings& settings) {
  ExtraTestPrediction out = named("blank test", "frame travel at the peak force", "m");
  bool any_exact = false, all_corrected = true;
  for (const Effect& e : effect_registry())
    if (e.exact()) {
      any_exact = true;
      all_corrected = all_corrected && settings.candidates.corrected.count(e.name) > 0;
    }
  if (!any_exact || all_corrected) {
    out.not_available = any_exact ? "already run: every test's frame travel is subtracted" : "no effect acts on the frame";
    return out;
  }
  // The blank run's travel is subtracted from the oedometer curve: it decides when it moves
  // that curve at its peak by more than the curve's packing band there.
  for (std::size_t t = 0; t < pa.size() && t < pb.size(); ++t) {
    ExtraTestPrediction p = out;
    p.on_test = pa[t].name;
    p.value_a = blank_travel(pa[t], a);
    p.value_b = blank_travel(pb[t], b);
    const auto peak_band = [](const TestCurves& c) {
      return c.loading.scatter_m.empty() ? 0.0 : c.loading.scatter_m.back();
    };
    p.band = band_of(peak_band(pa[t]), peak_band(pb[t]));
    keep_more_separating(out, std::move(p));
  }
  if (!std::isfinite(out.value_a)) out.not_available = "the model predicts no noise band at the peak";
  return out;
}

ExtraTestPrediction variant_test(const DiagnosisModel& model, const TestVariant& variant, const Contender& a,
                                 const Contender& b) {
  ExtraTestPrediction out = named(variant.name, "", "");
  try {
    const TestSet va = predict_variant_with_effects(model, variant, a.values, a.effects);
    const TestSet vb = predict_variant_with_effects(model, variant, b.values, b.effects);
    for (const auto& reading : kVariantReadings) {
      ExtraTestPrediction p = compare_observable(variant.name, reading.observable, reading.unit, va, vb);
      if (p.not_available.empty()) keep_more_separating(out, std::move(p));
    }
    if (!std::isfinite(out.value_a)) out.not_available = "the model predicts no noise band for it";
  } catch (const ConfigError& e) {
    out.not_available = e.what();
  }
  return out;
}

std::string format_value(double v, const std::string& unit) {
  if (unit == "m") return fmt::format("{:.3f} mm", v * 1e3);
  if (unit == "Pa") return fmt::format("{:.3g} MPa", v / 1e6);
  return fmt::format("{:.4g}", v);
}

std::string describe(const DecisiveTest& d, double min_separation) {
  const std::string tie = fmt::format("{} and {} explain the data equally (AICc {:.1f} apart)", d.a.label, d.b.label,
                                      std::abs(d.a.delta_aicc - d.b.delta_aicc));
  if (d.best) {
    const ExtraTestPrediction& p = d.predictions[*d.best];
    return fmt::format("{}; a {} would decide: it reads {} {} for {} against {} for {}, {:.1f} noise bands apart{}",
                       tie, p.test, p.reading, format_value(p.value_a, p.unit), d.a.label,
                       format_value(p.value_b, p.unit), d.b.label, p.separation,
                       p.on_test.empty() ? "" : fmt::format(" (on test {})", p.on_test));
  }
  const ExtraTestPrediction* closest = nullptr;
  for (const auto& p : d.predictions)
    if (p.not_available.empty() && (!closest || p.separation > closest->separation)) closest = &p;
  return fmt::format("{}; no extra test the tool can simulate separates them by {:g} noise bands{}", tie,
                     min_separation,
                     closest ? fmt::format(" (the closest, a {}, by {:.1f})", closest->test, closest->separation) : "");
}

}  // namespace

std::optional<std::pair<Contender, Contender>> equally_explaining(const DiagnosisResult& d,
                                                                   const DiagnosisSettings& settings) {
  std::vector<Contender> models{Contender{"baseline", {}, d.baseline.values, 0.0}};
  // The lottery and the held-out check only ever take support away from a supported candidate.
  for (const auto& c : d.candidates)
    if (c.fitted && (c.supported || c.delta_aicc >= -settings.support.min_aicc_improvement))
      models.push_back(Contender{c.label, c.effects, c.fit.values, c.delta_aicc});
  const double aicc_tie = settings.decisive.aicc_tie;
  std::stable_sort(models.begin(), models.end(),
                   [](const Contender& x, const Contender& y) { return x.delta_aicc < y.delta_aicc; });
  if (models.size() < 2 || !(models[1].delta_aicc - models[0].delta_aicc <= aicc_tie)) return std::nullopt;
  return std::make_pair(models[0], models[1]);
}

DecisiveTest decisive_test(const DiagnosisModel& model, const TestSet& measured, const Contender& a,
                           const Contender& b, const DiagnosisSettings& settings) {
  DecisiveTest out;
  out.a = a;
  out.b = b;
  const TestSet pa = predict_with_effects(model, a.values, a.effects);
  const TestSet pb = predict_with_effects(model, b.values, b.effects);
  out.predictions.push_back(blank_test(a, b, pa, pb, settings));
  for (const auto& instrument : kInstruments) {
    const bool measured_already = std::any_of(measured.begin(), measured.end(), [&](const TestCurves& t) {
      return t.observables.count(instrument.observable) > 0;
    });
    if (measured_already) {
      out.predictions.push_back(named(instrument.test, instrument.observable, ""));
      out.predictions.back().not_available = "already measured";
      continue;
    }
    out.predictions.push_back(compare_observable(instrument.test, instrument.observable, "", pa, pb));
  }
  if (settings.decisive.simulate_variants)
    for (const auto& variant : model.test_variants()) out.predictions.push_back(variant_test(model, variant, a, b));
  for (std::size_t i = 0; i < out.predictions.size(); ++i) {
    const auto& p = out.predictions[i];
    if (p.not_available.empty() && p.separation >= settings.decisive.min_separation &&
        (!out.best || p.separation > out.predictions[*out.best].separation))
      out.best = i;
  }
  out.text = describe(out, settings.decisive.min_separation);
  return out;
}

}  // namespace graincal::diagnosis
