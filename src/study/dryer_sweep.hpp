#pragma once
// `calib sweep`: the friction grid of seeds/mixed_flow_dryer_particle_motion.txt (Table 1) on
// the dryer channel, on the native kernel or LIGGGHTS (the job's engine). Per case (wall friction, particle friction): mass flow,
// the binned velocity field, the dead-zone fraction and the spread of transit times
// (core/flow_record.hpp). Each case is kept in its folder under run_dir/cases
// (study/kept_runs.hpp), so a killed sweep resumes.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/dryer_job.hpp"
#include "study/kept_runs.hpp"

namespace graincal {

// One run of a case on an engine: the engine's name and generation and what else decides its
// result (the deck; nothing for the native kernel), both part of each case's key, and the run,
// which throws on failure (the sweep records the message and goes on).
struct DryerRunner {
  std::string engine;
  std::function<std::string(const DryerTest&)> fingerprint;
  std::function<DryerResult(const DryerTest&, const std::filesystem::path&, const std::function<void(const std::string&)>&)> run;
};
// "native" or "liggghts"; ConfigError otherwise.
DryerRunner make_dryer_runner(const std::string& engine);

struct DryerCase {
  double grain_wall_friction = 0, particle_friction = 0;
  KeptRun run;
  DryerResult result;
  std::string name() const;
};

struct DryerSweep {
  DryerJob job;
  std::string engine;  // the runner's
  std::vector<DryerCase> cases;  // particle friction major, wall friction ascending
  double wall_time_s = 0;
  std::size_t simulated = 0, reused = 0, failed = 0;
  nlohmann::json to_json() const;
};

// On make_dryer_runner(job.engine).
DryerSweep run_dryer_sweep(const DryerJob& job, const std::function<void(const std::string&)>& progress = {});

std::string format_dryer_sweep(const DryerSweep& sweep);

// sweep.json, sweep_table.csv (one row per case) and fields/<case>.csv (the binned field) in
// job.run_dir.
void write_dryer_sweep_files(const DryerSweep& sweep);

}  // namespace graincal
