#pragma once
// Planting one effect on a CI-scale engine job: the 40 mm oedometer of tests/data/ci_scale,
// predicted without and with the effect at the same baseline values, and the shift of every
// feature in bands of the packings' own scatter (what one lab specimen would show).
#include <filesystem>
#include <string>
#include <vector>

#include "core/job.hpp"
#include "diagnosis/residuals.hpp"

namespace graincal::test_support {

// G and mu_s free around the sunflower card; `seeds` packings per prediction.
CalibrationJob ci_effect_job(const std::string& name, const std::string& engine, std::vector<std::uint32_t> seeds);

// Predicts `job` at G 11 MPa, mu_s 0.6 without and with `effect` at `value` (its first
// parameter), prints every feature's shift and returns them (pooled over the tests).
std::vector<diagnosis::FeatureStats> planted_effect_shift(const CalibrationJob& job, const std::string& effect, double value);

// The pooled feature named `feature` (a test failure if absent).
const diagnosis::FeatureStats& feature_of(const std::vector<diagnosis::FeatureStats>& pooled, const std::string& feature);

}  // namespace graincal::test_support
