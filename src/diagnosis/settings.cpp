#include "diagnosis/settings.hpp"

namespace graincal::diagnosis {

DiagnosisSettings analytic_diagnosis_profile() { return DiagnosisSettings{}; }

// Each choice and the measurement behind it: docs/decisions/0002-dem-diagnosis-profile.md.
DiagnosisSettings dem_diagnosis_profile(int evaluations) {
  DiagnosisSettings s;
  s.optimizer.algorithm = "lm";
  s.optimizer.max_evaluations = evaluations;
  s.optimizer.relative_x_tolerance = 1e-3;
  s.optimizer.relative_f_tolerance = 1e-4;
  s.optimizer.initial_step = 0.15;
  s.jacobian_step = 0.05;
  s.baseline.max_evaluations = 2 * evaluations;
  s.candidates.prune_by_signature = false;
  s.candidates.scan_points = 4;
  s.candidates.scan_every_effect = true;
  s.candidates.scan_steps_baseline = true;
  s.projection.project = true;
  s.projection.refit_from_projected = true;
  s.polish.count = 2;
  s.polish.evaluations = evaluations;
  s.pairs.pool = 2;  // at most one pair: each fit costs `evaluations` DEM predictions
  s.holdout.mode = HoldoutMode::automatic;
  s.holdout.leaders = 2;
  s.holdout.vetoes = false;
  s.segments.weigh_observables_by_noise = true;
  s.segments.max_observable_noise_weight = std::numeric_limits<double>::infinity();
  return s;
}

}  // namespace graincal::diagnosis
