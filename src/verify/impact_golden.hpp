#pragma once
// The golden single-contact cases (tests/golden/impact/*.toml, Chung & Ooi, Granular Matter
// 13:643-656, 2011): loading a case file, measuring every quantity a file may name from an
// ImpactResult, and checking it against the file's [expected] values (relative
// [tolerance]s) and [lower_bound]/[upper_bound]s. Shared by the unit tests of both engines
// and by `calib crosscheck`.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/impact_case.hpp"

namespace graincal::verify {

// tests/golden/impact in the source tree.
std::filesystem::path golden_impact_dir();
// Case names (file stems), sorted.
std::vector<std::string> golden_impact_cases();

struct GoldenCase {
  std::string name;
  std::string description;
  ImpactCase input;
  std::map<std::string, double> expected, tolerance, lower_bound, upper_bound;
};

// Throws std::runtime_error on a malformed file.
GoldenCase load_golden_case(const std::filesystem::path& file);

// contact_duration_s, max_overlap_m, restitution, tangential_restitution, rebound_angle_deg,
// angular_velocity_y_rad_s, friction_impulse_ratio, final_velocity_x_m_s,
// final_angular_velocity_y_rad_s, separated.
std::map<std::string, double> measure_impact(const ImpactCase& c, const ImpactResult& r);

struct GoldenCheck {
  std::string quantity;
  std::string kind;        // "expected", "lower_bound" or "upper_bound"
  double measured = 0;
  double reference = 0;    // expected value or bound
  double rel_error = 0;    // |measured - expected| / |expected| (0 for bounds)
  double tolerance = 0;    // relative (expected) or 0 (bounds)
  bool pass = false;
};

// One check per [expected] entry and per bound. Throws std::runtime_error when the file names
// an unknown quantity or an expected value without a tolerance.
std::vector<GoldenCheck> check_golden(const GoldenCase& gc, const std::map<std::string, double>& measured);

// Engine agreement: every quantity the case checks (expected or bounded), the relative
// difference |a - b| / |reference| with the expected value as reference where there is one,
// else |b|. The tolerance is kEngineAgreement.
// 0.5 %: both engines integrate the same Hertz-Mindlin law with velocity Verlet at the same
// timestep, so they differ by rounding and by the order of force terms; a contact counted one
// step longer is 1/2000 = 5e-4 of the duration, ten times below the bound.
inline constexpr double kEngineAgreement = 0.005;
struct EngineDifference {
  std::string quantity;
  double a = 0, b = 0;
  double rel_difference = 0;
  bool pass = false;
};
std::vector<EngineDifference> compare_engines(const GoldenCase& gc, const std::map<std::string, double>& a,
                                              const std::map<std::string, double>& b);

}  // namespace graincal::verify
