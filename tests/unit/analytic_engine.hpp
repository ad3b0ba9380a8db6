#pragma once
// An analytic stand-in engine for tests of the fit machinery (no DEM): a Hertzian bed,
// displacement d = a (F / G)^(2/3) (1 + b (0.6 - mu_s)) on loading, elastic recovery
// e (1 + mu_s) of the Hertzian part on unloading. It counts its runs, can be told to fail, and to take its time.
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <optional>
#include <thread>

#include "core/engine.hpp"
#include "core/scenario_json.hpp"

namespace graincal::fakes {

class AnalyticEngine final : public Engine {
 public:
  std::function<bool(const Scenario&)> fails_when;  // optional
  // optional: the failure of the n-th run (1-based), if it fails
  std::function<std::optional<Failure>(int run)> failure_of_run;
  mutable std::atomic<int> runs{0};
  std::chrono::milliseconds run_time{0};  // a run takes this long (to provoke races)

  std::string name() const override { return "analytic"; }
  std::string version() const override { return "analytic-1"; }
  std::string fingerprint(const Scenario& s) const override { return "analytic-1\n" + to_json(s).dump(); }

  Expected<SimulationResult> run(const Scenario& s, const std::filesystem::path&, const ProgressFn&) const override {
    const int run_number = ++runs;
    std::this_thread::sleep_for(run_time);
    if (failure_of_run)
      if (auto failure = failure_of_run(run_number)) return tl::unexpected(*failure);
    if (fails_when && fails_when(s)) return fail(Failure::Kind::lost_atoms, "ERROR: Lost atoms (analytic stand-in)");
    const double g = s.material.particle.shear_modulus_pa, mu = s.material.particle_particle.static_friction;
    const auto hertz = [&](double f) { return 0.05 * std::pow(f / g, 2.0 / 3.0) * (1 + 0.8 * (0.6 - mu)); };
    const double peak = s.protocol.target_force_n;
    SimulationResult r;
    auto& t = r.series;
    const auto row = [&](int stage, double d, double f) {
      t.time_s.push_back(static_cast<double>(t.size()) * 1e-3);
      t.stage.push_back(stage);
      t.piston_z_m.push_back(0.04 - d);
      t.piston_force_n.push_back(f);
      t.base_force_n.push_back(0.7 * f);
      t.wall_vertical_force_n.push_back(0.3 * f);
      t.wall_radial_force_n.push_back(0.4 * f);
      t.kinetic_energy_j.push_back(0);
      t.bed_height_m.push_back(0.04 - d);
    };
    const double seat = 0.5e-3;
    for (int k = 0; k <= 400; ++k) {
      const double f = peak * k / 400.0;
      row(k == 0 ? 2 : 3, seat + hertz(f), f);
    }
    const double d_peak = seat + hertz(peak);
    for (int k = 1; k <= 200; ++k) {
      const double f = peak - (peak - s.protocol.end_force_n) * k / 200.0;
      row(4, d_peak - 0.4 * (1 + mu) * (hertz(peak) - hertz(f)), f);
    }
    r.particle_count = 100;
    r.particle_mass_kg = 0;
    r.fill_porosity = 0.4;
    r.bed_height_after_fill_m = 0.04;
    r.timestep_s = 1e-5;
    r.rayleigh_time_s = 4e-5;
    r.engine = name();
    r.engine_version = version();
    return r;
  }
};

}  // namespace graincal::fakes
