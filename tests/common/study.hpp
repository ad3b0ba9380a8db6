#pragma once
// Runs an example's sensitivity study quietly in a run folder of the test's own.
#include <filesystem>
#include <sstream>
#include <string>

#include "evaluate/engines.hpp"
#include "study/sensitivity_study.hpp"
#include "io/config.hpp"

namespace graincal::study_test {

// The job of `example` (relative to the source tree) with its runs under /tmp/<run_folder>;
// `parallel_runs` 0 keeps the job's own.
inline SensitivityReport run_example_study(const std::string& example, const std::string& run_folder,
                                           int parallel_runs = 0) {
  CalibrationJob job = load_job_file(std::filesystem::path(GRAINCAL_SOURCE_DIR) / example);
  job.run_dir = std::filesystem::temp_directory_path() / run_folder;
  if (parallel_runs > 0) job.parallel_runs = parallel_runs;
  const auto engine = make_engine(job.engine, job.mpi_ranks, job.run_dir);
  Evaluator evaluator(*engine, job.run_dir, job.parallel_runs);
  std::ostringstream quiet;
  ProgressBoard board(quiet);
  return run_sensitivity(job, evaluator, board);
}

}  // namespace graincal::study_test
