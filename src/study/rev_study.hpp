#pragma once
// `calib rev`: the pea REV study of seeds/pea_rev_uniaxial_compression_brief.md on the native
// kernel or LIGGGHTS. Every thickness of the series is filled and compressed on every packing seed; each
// run's observables (porosity, the EN 1991-4 effective modulus, k_x and k_y) carry their seed
// scatter into the REV decision (analysis/rev_decision.hpp). Each finished run is kept in its
// folder under run_dir/rev, so a killed study resumes without redoing it.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/chamber_observables.hpp"
#include "analysis/rev_decision.hpp"
#include "io/rev_job.hpp"

namespace graincal {

struct RevRun {
  double thickness_m = 0;
  std::uint32_t packing_seed = 0;
  std::filesystem::path folder;
  bool ok = false;
  bool reused = false;  // read back from an earlier study's folder
  std::string error;    // why the run failed
  ChamberResult result;
  ChamberObservables observables;
};

struct RevStudy {
  RevJob job;
  std::vector<RevRun> runs;  // thickness-major, seeds in the job's order
  RevDecision decision;
  double wall_time_s = 0;
  std::size_t simulated = 0, reused = 0, failed = 0;
  nlohmann::json to_json() const;
};

using RevProgressFn = std::function<void(const std::string&)>;

// How one chamber test is simulated: the engine's name and version (part of each run's key,
// so that the engines never share a run folder) and the run itself, which throws
// std::runtime_error for a failed run and ConfigError for a test it cannot take.
struct ChamberRunner {
  std::string engine;
  std::function<ChamberResult(const ChamberTest&, const std::filesystem::path&)> run;
};
// "native" (native/chamber.hpp) or "liggghts" (the serial LIGGGHTS deck, liggghts/chamber_deck.hpp).
ChamberRunner make_chamber_runner(const std::string& engine);

RevStudy run_rev_study(const RevJob& job, const ChamberRunner& runner, const RevProgressFn& progress = {});

// The REV table as text: per thickness each quantity's mean, seed scatter and p against the
// thickest, then the decision.
std::string format_rev_study(const RevStudy& study);

// rev.json, rev_table.csv (per thickness), rev_runs.csv (per run), curves/<run>.csv (the
// loading and unloading branches) and profiles/T<mm>mm.csv (per thickness along sigma_z: k_x,
// k_y and the per-step modulus, mean and seed scatter) in job.run_dir.
void write_rev_files(const RevStudy& study);

}  // namespace graincal
