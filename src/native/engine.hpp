#pragma once
// The native Hertz-Mindlin kernel behind the common Engine interface.
#include "core/engine.hpp"
#include "native/fill_cache.hpp"
#include "native/oedometer.hpp"

namespace graincal::native {

class NativeEngine final : public Engine {
 public:
  explicit NativeEngine(KernelOptions kernel = {}) : kernel_(kernel) {}
  std::string name() const override { return "native"; }
  std::string version() const override;
  std::string fingerprint(const Scenario& scenario) const override;
  // EEPA plasticity (native/normal_edinburgh.hpp), SJKR cohesion (native/cohesion_sjkr.hpp) and
  // rigid 3-sphere clumps (native/rigid_bodies.hpp).
  bool supports(EngineCapability capability) const override {
    return capability == EngineCapability::plastic_contacts || capability == EngineCapability::cohesion ||
           capability == EngineCapability::multisphere_clumps;
  }
  Expected<SimulationResult> run(const Scenario& scenario, const std::filesystem::path& work_dir,
                                 const graincal::ProgressFn& progress) const override;

  // Fills held for the runs of this engine (the process's fit, diagnosis or sensitivity run).
  FillCache& fills() const { return fills_; }

 private:
  KernelOptions kernel_;  // not in the fingerprint: it changes no result
  mutable FillCache fills_;
};

}  // namespace graincal::native
