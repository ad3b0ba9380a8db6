#pragma once
// `calib sensitivity`: the engine-independent methods of analysis/sensitivity.hpp and the
// profile likelihood of analysis/identifiability.hpp run over a job's [[free]] parameters,
// with FitProblem::evaluate as the BatchModel (so every design runs as one parallel,
// cached batch) and the observables of analysis/observable_set.hpp averaged over packing seeds.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/identifiability.hpp"
#include "analysis/observable_set.hpp"
#include "core/observable_registry.hpp"
#include "analysis/sensitivity.hpp"
#include "core/job.hpp"
#include "evaluate/evaluator.hpp"
#include "evaluate/progress.hpp"

namespace graincal {

// One output column: an observable of one test ("nrmse" spans all tests). Named after the
// observable, prefixed "<test>:" when the job has more than one test.
struct ObservableColumn {
  std::string name;
  std::string observable;
  std::size_t test = 0;
  ObservableKind kind = ObservableKind::compression;
};

// What one design point gave: per column the mean over packing seeds and the sample
// standard deviation over seeds (NaN with one seed).
struct StudyPoint {
  std::vector<double> unit_x, physical;
  std::vector<double> mean, seed_std;
  bool failed = false;
};

struct ProfileReport {
  std::string parameter;
  ProfileLikelihood profile;
  std::vector<double> grid_physical, chi2;
  double lower_physical = 0, upper_physical = 0;  // 95 % interval
};

struct SensitivityReport {
  std::string method;
  std::vector<std::string> parameters;
  std::vector<Scale> scales;  // per parameter, as in [[free]]
  std::vector<ObservableColumn> columns;
  std::vector<StudyPoint> points;  // every evaluated point, in order
  // Per column: the median over points of the seed standard deviation (the noise floor a
  // sensitivity has to rise above); NaN with one seed.
  std::vector<double> seed_scatter;
  bool packing_varies = false;     // numerics.fill.fill_with_reference_material = false
  std::optional<OatResult> oat;
  std::optional<MorrisResult> morris;
  std::optional<SobolResult> sobol;
  std::optional<GridSweepResult> grid;
  // method = "profile": local (Fisher) identifiability and profile likelihoods at the center.
  std::optional<IdentifiabilityResult> identifiability;
  nlohmann::json identifiability_json;
  std::vector<ProfileReport> profiles;
  int simulations_run = 0, cache_hits = 0;
  double wall_time_s = 0;
};

// The columns a job's sensitivity settings ask for (all known observables when none named).
std::vector<ObservableColumn> study_columns(const CalibrationJob& job);

// Runs job.sensitivity (which must be set).
SensitivityReport run_sensitivity(const CalibrationJob& job, Evaluator& evaluator, ProgressBoard& board);


}  // namespace graincal
