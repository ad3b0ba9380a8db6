#pragma once
// Multi-fidelity: a diagnosis made on a fast model (the native kernel) re-run on a reference
// model (LIGGGHTS) at its own answers: the baseline and the leading candidates' fitted values,
// one prediction each, so that the report can say where the two models differ. The search
// stays on the fast model; the reference only scores what it found.
#include <string>
#include <vector>

#include "diagnosis/diagnosis.hpp"

namespace graincal::diagnosis {

struct ConfirmedFit {
  std::string label;  // "baseline" or the candidate's label
  std::vector<std::string> effects;
  double gap_explored = 0, gap_confirmed = 0;        // RMS of the weighted residuals
  double excess_explored = 0, excess_confirmed = 0;  // beyond the noise band (excess_gap)
  // 1 - gap / baseline gap, on each model (0 for the baseline).
  double reduction_explored = 0, reduction_confirmed = 0;
};

struct Confirmation {
  std::string explored_on, confirmed_on;  // model names
  std::vector<ConfirmedFit> fits;         // the baseline first, then the leaders in the explored ranking
  std::vector<std::string> not_confirmed;  // leaders the reference model cannot run, with why
  int predictions = 0;
  // The best candidate's reduction on the reference is at least half of the explored one
  // (true when the diagnosis named none and the reference confirms that the leaders close little).
  bool agrees = true;
  std::string summary;  // one paragraph, for the report and the console
};

// At most `leaders` fitted candidates, best first (d.candidates' order). The explored scores are
// those of the residuals d kept; the reference predicts each fit once. The labels name the two
// models in the report (empty: their name()).
Confirmation confirm_diagnosis(const DiagnosisResult& d, const DiagnosisModel& explored, const DiagnosisModel& reference,
                               const TestSet& measured, const SegmentSettings& segments, std::size_t leaders = 2,
                               const std::string& explored_label = {}, const std::string& reference_label = {});

}  // namespace graincal::diagnosis
