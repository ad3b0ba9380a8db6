#pragma once
// Which extra measurement would decide between two models that explain the data equally (the
// baseline or fitted candidates whose AICc lie within DecisiveTestSettings::aicc_tie): every
// test the tool can predict, from the model itself at each model's fitted parameters, and how
// many noise bands apart the two predictions lie.
//   blank test          the piston on the empty base: the frame's travel at the peak force,
//                       which is what the exact effects do to an empty cylinder (no grains)
//   base load cell,     the predicted base/piston ratio and lateral stress ratio K, where no
//   wall pressure cell  test measured them
//   variant tests       DiagnosisModel::test_variants (a second diameter, a second bed
//                       height): their peak strain, residual strain and unloading modulus
// Why these and how checked: docs/decisions/0012-decisive-test-and-partial-explanations.md.
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "diagnosis/curves.hpp"
#include "diagnosis/model.hpp"
#include "diagnosis/parameters.hpp"
#include "diagnosis/settings.hpp"

namespace graincal::diagnosis {

struct DiagnosisResult;

// A model the data support: the baseline ("baseline", no effects) or a fitted candidate.
struct Contender {
  std::string label;
  std::vector<std::string> effects;
  ParamValues values;
  double delta_aicc = 0;  // against the baseline
};

// One extra test's prediction by both contenders.
struct ExtraTestPrediction {
  std::string test;     // "blank test", "base load cell", a variant's name
  std::string reading;  // what it reads, e.g. "frame travel at the peak force" or an observable
  std::string unit;     // SI unit of the values ("" for ratios and strains)
  std::string on_test;  // which of the job's tests (the most separating one)
  std::string not_available;  // why it was not predicted (already measured, cannot simulate)
  double value_a = std::numeric_limits<double>::quiet_NaN();
  double value_b = std::numeric_limits<double>::quiet_NaN();
  double band = std::numeric_limits<double>::quiet_NaN();  // one specimen's noise band
  double separation = 0;                                   // |value_a - value_b| / band
};

struct DecisiveTest {
  Contender a, b;
  std::vector<ExtraTestPrediction> predictions;
  std::optional<std::size_t> best;  // the most separating prediction, if it reaches min_separation
  std::string text;
};

// The two best models by AICc (the baseline at 0) when they lie within
// DecisiveTestSettings::aicc_tie of each other. The contenders are the baseline, the supported
// candidates and those that only miss support's AICc margin; one that lost its support to the
// packing lottery or the held-out data is none. Empty: none tie.
std::optional<std::pair<Contender, Contender>> equally_explaining(const DiagnosisResult& d,
                                                                   const DiagnosisSettings& settings);

// Predicts every extra test for `a` and `b` and names the one that separates them most.
DecisiveTest decisive_test(const DiagnosisModel& model, const TestSet& measured, const Contender& a,
                           const Contender& b, const DiagnosisSettings& settings);

}  // namespace graincal::diagnosis
