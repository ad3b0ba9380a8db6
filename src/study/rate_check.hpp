#pragma once
// The rate-convergence check of a job: how far faster piston stages move one test's curve,
// against how far the packing moves it. The same packings (the fill does not depend on the
// compression speed-ups, so each seed's bed is shared) are compressed at the job's speed-ups
// and at multiples of them; the shift a faster run causes on its own packing is the price of
// its speed, the spread between packings at the job's speed-ups is the noise any fit lives
// with. A speed-up whose mean shift stays below a fraction of that spread is as good as the
// slow one for a fit. Each packing's shift also holds the chaos that any change of speed sets
// off; the mean over packings averages it down, so more seeds make the verdict firmer.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/job.hpp"
#include "evaluate/evaluator.hpp"

namespace graincal {

struct RateCheckSettings {
  std::size_t test = 0;                     // index into job.tests
  // Packings (at least 2, for the band): the job's seeds first, then the next numbers after them.
  std::size_t seeds = 2;
  std::vector<double> preload_factors{2, 4, 8};  // times the job's preload_speedup
  std::vector<double> loading_factors{2};        // times the job's piston_speedup
  // A speed-up passes while its RMS shift is at most this fraction of the packing band: the
  // fit's residual then grows by at most sqrt(1 + 0.5^2) - 1 = 12 % from the rate.
  double tolerance = 0.5;
  std::size_t grid_points = 40;             // per branch (the diagnosis's force grids)
};

struct RateCheckRow {
  double preload_speedup = 0, piston_speedup = 0;
  double mean_steps = 0, mean_wall_time_s = 0;
  double shift_rms_m = 0;         // RMS over the grid of the mean paired shift over packings
  double peak_travel_shift_m = 0;  // mean over seeds, signed
  bool passes = false;
  bool confirmation = false;       // the combination of the best preload and loading factors
  std::vector<std::string> failures;
};

struct RateCheckResult {
  std::string test_name;
  std::vector<std::uint32_t> seeds;
  double band_rms_m = 0;           // packing spread at the job's speed-ups (standard deviation)
  double peak_travel_band_m = 0;
  RateCheckRow baseline;
  std::vector<RateCheckRow> rows;  // the candidates, then the confirmation run if any
  double recommended_preload_speedup = 0, recommended_piston_speedup = 0;
  double recommended_approach_speedup = 0;  // 0: the job has no fast approach
  double steps_saved_fraction = 0;  // 1 - steps(recommended) / steps(baseline)
  int simulations_run = 0, cache_hits = 0;
  nlohmann::json to_json() const;
};

// approach_speedup multiplies the simulated preload speed, so a faster preload would carry the
// approach with it (x256 with calib init's 6.25 approaches at 0.27 m/s, which moved the
// full-size curves at the truth: docs/decisions/0010). The check and its advice keep the
// approach at the job's speed, or at the preload's where that is faster; 0 (no fast approach)
// stays 0.
double approach_speedup_for(double approach_speedup, double job_preload_speedup, double preload_speedup);

// Runs the check at the [[free]] parameters' start values (the job's material otherwise).
// Throws ConfigError for settings it cannot use (fewer than two seeds, a test index out of range,
// a factor below 1).
RateCheckResult check_rates(const CalibrationJob& job, Evaluator& evaluator, const RateCheckSettings& settings,
                            const std::function<void(const std::string&)>& say = {});

// The table and the recommendation, as calib ratecheck prints them.
std::string format_rate_check(const RateCheckResult& result);

}  // namespace graincal
