// calib sensitivity job.toml: the job's [sensitivity] study (oat, morris, sobol, grid or
// profile) over its [[free]] parameters, through the same cached, parallel evaluator as fit.
#include <cmath>
#include <iostream>

#include <fmt/format.h>

#include "commands.hpp"
#include "core/error.hpp"
#include "evaluate/engines.hpp"
#include "report/sensitivity_report.hpp"
#include "io/config.hpp"

namespace graincal::cli {
namespace {

void print_identifiability(const SensitivityReport& r) {
  if (!r.identifiability) {
    std::cout << "identifiability: the Jacobian could not be computed (a run failed)\n";
    return;
  }
  const IdentifiabilityResult& id = *r.identifiability;
  std::cout << fmt::format("Fisher eigenvalues (unit box):");
  for (Eigen::Index i = 0; i < id.eigenvalues.size(); ++i) std::cout << fmt::format(" {:.4g}", id.eigenvalues(i));
  std::cout << fmt::format("\ncondition number {:.4g}, rank {}\n", id.condition_number, id.fisher_rank);
  for (std::size_t p = 0; p < r.parameters.size(); ++p) {
    const auto& flag = id.parameters[p];
    std::cout << fmt::format("  {:<24} se(unit) {:<10.4g} {}", r.parameters[p], id.standard_error(static_cast<Eigen::Index>(p)),
                             flag.identifiable ? "identifiable" : "NOT PINNED: " + flag.reason);
    if (!flag.identifiable)
      if (const auto test = suggest_extra_test(r.parameters[p])) std::cout << "; try " << *test;
    std::cout << "\n";
  }
  for (const auto& p : r.profiles)
    std::cout << fmt::format("  profile {:<16} 95% [{}{:.4g}, {:.4g}{}]\n", p.parameter, p.profile.lower_found ? "" : "<=",
                             p.lower_physical, p.upper_physical, p.profile.upper_found ? "" : " (bound)");
}

}  // namespace

void register_sensitivity(CLI::App& app) {
  struct Options {
    std::string job_file, out_dir;
    JobRunOptions run;
  };
  auto options = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("sensitivity", "sensitivity study of the job's [sensitivity] section (oat, morris, "
                                                "sobol, grid, profile) over its [[free]] parameters");
  cmd->add_option("job", options->job_file, "calibration job with a [sensitivity] section (TOML)")
      ->required()
      ->check(CLI::ExistingFile);
  add_job_run_options(cmd, options->run);
  cmd->add_option("--out", options->out_dir, "where the tables and plots go (default: <run_dir>/sensitivity)");
  cmd->callback([options] {
    run_command([&] {
      CalibrationJob job = load_job_file(options->job_file);
      if (!job.sensitivity) throw ConfigError(options->job_file + ": no [sensitivity] section");
      const auto engine = engine_for_job(job, options->run);
      ProgressBoard board(std::cerr);
      Evaluator evaluator(*engine, job.run_dir, simulations_at_once(job), &board, job.executor.retries);
      const SensitivityReport report = run_sensitivity(job, evaluator, board);
      const std::filesystem::path out =
          options->out_dir.empty() ? job.run_dir / "sensitivity" : std::filesystem::path(options->out_dir);
      write_sensitivity_outputs(report, out);
      std::cout << fmt::format("{}: {} design points, {} simulations run, {} from cache, {:.1f} s\n", report.method,
                               report.points.size(), report.simulations_run, report.cache_hits, report.wall_time_s);
      for (std::size_t j = 0; j < report.columns.size(); ++j)
        std::cout << fmt::format("  {:<28} {:<12} seed scatter (median std) {:.4g}\n", report.columns[j].name,
                                 to_string(report.columns[j].kind), report.seed_scatter[j]);
      if (report.method == "profile") print_identifiability(report);
      std::cout << fmt::format("results in {}\n", out.string());
      set_exit_code(0);
    }, 1);
  });
}

}  // namespace graincal::cli
