#pragma once
// FAKE. An analytic stand-in for a DEM oedometer, for testing the diagnosis logic only.
// Its formulas are invented to be smooth, fast and to give every effect a distinct
// signature; they are NOT a model of grain physics and must never calibrate anything.
//
// Loading (strain e = d / H0, stress s = F / A, displacement zeroed at the preload F0):
//   e(F) = S (1 - exp(-(F - F0) / F_s))                     seating, S = 0.15 (0.64 - phi0)
//        + C_h [ (m_J s / G_eff)^p - (m_J s0 / G_eff0)^p ]   Hertz-like bed compression, C_h = 1.2
//   p = 2/3 (1 + 0.4 w)  (a polydisperse bed stiffens less progressively)
//   G_eff = G (1 + 0.6 mu_s + 1.2 mu_r) (1 + 0.3 (alpha - 1) s / 1e5 Pa)
//   phi0 = 0.62 - 0.06 mu_s - 0.1 mu_r + 0.12 w + dphi   (fill solid fraction)
//   Janssen: x = 4 mu_w K H0 / D, base/piston = exp(-x), m_J = (1 - exp(-x)) / x,
//            mu_w = ratio mu_s, K = (1 - sin atan mu_s) (1 + 0.15 (ratio - 1))
// Unloading from the peak strain e_p to e_p - e_rec, with u = (F - F_end) / (F_max - F_end):
//   e(F) = e_p - e_rec (1 - u^n),  n = 0.55 + 0.3 c_r,
//   e_rec = 0.55 (1 - 0.5 mu_s - 0.8 mu_r) (1 - lambda_p) / (1 + (alpha - 1)) e_hertz(F_max)
// Effects: contact_plasticity (lambda_p), wall_friction (ratio), particle_shape (alpha),
// polydispersity (w), packing_density (dphi). machine_compliance is exact and applied by the
// diagnosis layer, so the fake does not implement it.
#include <string>
#include <vector>

#include "diagnosis/model.hpp"

namespace graincal::diagnosis {

struct FakeTestSpec {
  std::string name;
  double diameter_m = 0.1;
  double bed_height_m = 0.06;
  double preload_force_n = 100;
  double target_force_n = 785;
  double end_force_n = 10;
};

class FakeOedometer : public DiagnosisModel {
 public:
  // scatter_fraction: the seed-scatter band, as a fraction of each test's peak displacement
  // (and of each observable's value).
  explicit FakeOedometer(std::vector<FakeTestSpec> tests, std::size_t loading_points = 40,
                         std::size_t unloading_points = 30, double scatter_fraction = 0.005);

  std::string name() const override { return "fake_oedometer (analytic FAKE, tests only)"; }
  std::vector<ParamSpec> baseline_parameters() const override;
  ParamValues nominal() const override;
  bool implements(const std::string& effect_name) const override;
  TestSet predict(const ParamValues& values, const std::vector<std::string>& active_effects) const override;
  // Twice the diameter, and half the bed: the same formulas on scaled test specs.
  std::vector<TestVariant> test_variants() const override;
  TestSet predict_variant(const TestVariant& variant, const ParamValues& values,
                          const std::vector<std::string>& active_effects) const override;

  // Three tests at CI scale: two diameters, two target forces.
  static std::vector<FakeTestSpec> default_tests();
  // The baseline "truth" the self-check plants (sunflower-like numbers).
  static ParamValues reference_truth();

 private:
  std::vector<FakeTestSpec> tests_;
  std::size_t loading_points_;
  std::size_t unloading_points_;
  double scatter_fraction_;
};

}  // namespace graincal::diagnosis
