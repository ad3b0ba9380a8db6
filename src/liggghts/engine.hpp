#pragma once
// The LIGGGHTS engine: deck writer -> runner -> output parser.
#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "core/chamber.hpp"
#include "core/dryer.hpp"
#include "core/engine.hpp"
#include "core/packing.hpp"
#include "core/triaxial.hpp"
#include "liggghts/deck_writer.hpp"
#include "core/executor.hpp"
#include "runner/launcher.hpp"

namespace graincal::liggghts {

struct LiggghtsOptions {
  std::string executable = "liggghts";
  int mpi_ranks = 1;                          // > 1 runs under mpirun -np
  std::filesystem::path packing_cache_dir;    // fills are shared here, keyed by their deck's hash
  ExecutorSettings executor;                  // where fill and compression runs go (local or Slurm)
  const std::atomic<bool>* cancel = nullptr;  // true: end the runs (the user's Ctrl-C)
};

class LiggghtsEngine final : public Engine {
 public:
  explicit LiggghtsEngine(LiggghtsOptions options);
  std::string name() const override { return "liggghts"; }
  std::string version() const override;
  std::string fingerprint(const Scenario& scenario) const override;
  // edinburgh (EEPA) contacts, fix multisphere clumps (serial runs only) and sjkr cohesion.
  bool supports(EngineCapability /*capability*/) const override { return true; }
  Expected<SimulationResult> run(const Scenario& scenario, const std::filesystem::path& work_dir,
                                 const ProgressFn& progress) const override;
  // The cached fill folder of `scenario` (runs the fill deck when it is not cached); it holds
  // kPackingDump.
  Expected<std::filesystem::path> fill(const Scenario& scenario, const ProgressFn& progress) const;
  // Compresses a given packing of spheres as run() compresses the fill's (the cross-checks'
  // regular packings).
  Expected<SimulationResult> compress(const Scenario& scenario, const Packing& packing,
                                      const std::filesystem::path& work_dir, const ProgressFn& progress) const;
  // The cuboid chamber test (liggghts/chamber_deck.hpp): its deck run in work_dir and read back.
  Expected<ChamberResult> run_chamber(const ChamberTest& test, const std::filesystem::path& work_dir) const;
  // The dryer channel (liggghts/dryer_deck.hpp), serial only (fix multisphere): its deck run in
  // work_dir and read back (liggghts/dryer_output.hpp); `progress` gets a line now and then.
  Expected<DryerResult> run_dryer(const DryerTest& test, const std::filesystem::path& work_dir,
                                  const std::function<void(const std::string&)>& progress = {}) const;
  // The triaxial test (liggghts/triaxial_deck.hpp) from `start`: its deck run in work_dir and
  // read back (liggghts/triaxial_output.hpp). Serial: the specimen is small.
  Expected<TriaxialResult> run_triaxial(const TriaxialTest& test, const TriaxialPacking& start,
                                        const std::filesystem::path& work_dir) const;

 private:
  // The compression deck (or the clump deck, which fills too) run in work_dir and read back.
  Expected<SimulationResult> run_deck(const Scenario& scenario, const DeckFiles& deck, const Packing& packing,
                                      const std::filesystem::path& work_dir, const ProgressFn& progress) const;
  LiggghtsOptions options_;
  std::shared_ptr<const Launcher> launcher_;
  mutable std::string version_;
  mutable std::mutex version_mutex_;
};

}  // namespace graincal::liggghts
