#include "diagnosis/confirm.hpp"

#include <algorithm>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "diagnosis/effects/registry.hpp"
#include "diagnosis/stages/stages.hpp"

namespace graincal::diagnosis {

namespace {

struct Scores {
  double gap = 0, excess = 0;
};

Scores score(const std::vector<ResidualEntry>& r) { return {rms_gap(r, kAllResiduals), excess_gap(r)}; }

// Why the reference cannot run a candidate (empty: it can).
std::string unsupported(const DiagnosisModel& reference, const Candidate& c) {
  for (const auto& name : c.effects)
    if (!supports(reference, find_effect(name))) return fmt::format("{} does not implement {}", reference.name(), name);
  return {};
}

}  // namespace

Confirmation confirm_diagnosis(const DiagnosisResult& d, const DiagnosisModel& explored, const DiagnosisModel& reference,
                               const TestSet& measured, const SegmentSettings& segments, std::size_t leaders,
                               const std::string& explored_label, const std::string& reference_label) {
  Confirmation out;
  out.explored_on = explored_label.empty() ? explored.name() : explored_label;
  out.confirmed_on = reference_label.empty() ? reference.name() : reference_label;
  // The explored scores from the residuals the diagnosis kept; the reference predicts anew.
  const auto add = [&](const std::string& label, const FitResult& fit) {
    ConfirmedFit f;
    f.label = label;
    f.effects = fit.effects;
    const Scores e = score(fit.residuals);
    const Scores c = score(residuals_at(reference, measured, fit.effects, fit.values, segments));
    out.predictions += 1;
    f.gap_explored = e.gap;
    f.excess_explored = e.excess;
    f.gap_confirmed = c.gap;
    f.excess_confirmed = c.excess;
    if (!out.fits.empty()) {
      f.reduction_explored = reduction(out.fits.front().gap_explored, f.gap_explored);
      f.reduction_confirmed = reduction(out.fits.front().gap_confirmed, f.gap_confirmed);
    }
    out.fits.push_back(f);
  };
  add("baseline", d.baseline);
  std::size_t taken = 0;
  for (const Candidate& c : d.candidates) {
    if (taken == leaders) break;
    if (!c.fitted) continue;
    ++taken;
    if (std::string why = unsupported(reference, c); !why.empty()) {
      out.not_confirmed.push_back(fmt::format("{}: {}", c.label, why));
      continue;
    }
    add(c.label, c.fit);
  }
  const Candidate* best = d.best_candidate();
  std::string best_line;
  if (best) {
    const auto it = std::find_if(out.fits.begin() + 1, out.fits.end(), [&](const ConfirmedFit& f) { return f.label == best->label; });
    if (it != out.fits.end()) {
      out.agrees = it->reduction_confirmed >= 0.5 * it->reduction_explored;
      best_line = fmt::format(" The named effect, {}, closes {:.0f} % of the gap on {} and {:.0f} % on {}: {}.", best->label,
                              100 * it->reduction_explored, out.explored_on, 100 * it->reduction_confirmed, out.confirmed_on,
                              out.agrees ? "the reference confirms it" : "the reference does NOT confirm it (less than half)");
    }
  }
  std::vector<std::string> rows;
  for (const ConfirmedFit& f : out.fits) {
    std::string row = fmt::format("{} {:.4g} / {:.4g} (beyond noise {:.4g} / {:.4g}", f.label, f.gap_explored, f.gap_confirmed,
                                  f.excess_explored, f.excess_confirmed);
    if (f.label != "baseline")
      row += fmt::format(", closes {:.0f} % / {:.0f} %", 100 * f.reduction_explored, 100 * f.reduction_confirmed);
    rows.push_back(row + ")");
  }
  out.summary = fmt::format("Confirmed on {} ({} predictions), gap on {} / on {}: {}.{}", out.confirmed_on, out.predictions,
                            out.explored_on, out.confirmed_on, fmt::join(rows, "; "), best_line);
  if (!out.not_confirmed.empty()) out.summary += fmt::format(" Not confirmed: {}.", fmt::join(out.not_confirmed, "; "));
  return out;
}

}  // namespace graincal::diagnosis
