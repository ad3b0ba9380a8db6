#pragma once
// The native Hertz-Mindlin kernel behind the common Engine interface.
#include "core/engine.hpp"

namespace graincal::native {

class NativeEngine final : public Engine {
 public:
  std::string name() const override { return "native"; }
  std::string version() const override;
  std::string fingerprint(const Scenario& scenario) const override;
  Expected<SimulationResult> run(const Scenario& scenario, const std::filesystem::path& work_dir,
                                 const graincal::ProgressFn& progress) const override;
};

}  // namespace graincal::native
