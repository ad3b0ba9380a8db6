// calib micromacro job.toml: triaxial tests over k_n and k_t / k_n with linear contact springs
// on the native kernel or LIGGGHTS; Young's modulus and Poisson's ratio against the Voigt and best-fit
// micro-macro formulas (study/micromacro_study.hpp).
#include <iostream>

#include <fmt/format.h>

#include "commands.hpp"
#include "io/micromacro_job.hpp"
#include "report/micromacro_plots.hpp"
#include "study/micromacro_study.hpp"

namespace graincal::cli {

void register_micromacro(CLI::App& app) {
  struct Options {
    std::string job_file;
    int parallel = 0;
    long particles = 0;
    std::string engine;
  };
  auto options = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("micromacro",
                                 "triaxial tests with linear contact springs over k_n and k_t/k_n (native kernel or LIGGGHTS): E and nu "
                                 "from the initial slopes against the Voigt and best-fit micro-macro formulas");
  cmd->add_option("job", options->job_file, "micro-macro job (TOML), e.g. data/examples/micromacro/job.toml")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--parallel", options->parallel, "simulations at once (default: the job's parallel_runs)");
  cmd->add_option("--particles", options->particles, "override the specimen's grain count")->check(CLI::Range(20L, 1000000L));
  cmd->add_option("--engine", options->engine,
                  "override the job's engine, native or liggghts; the results then go to <run_dir>-<engine>")
      ->check(CLI::IsMember({"native", "liggghts"}));
  cmd->callback([options] {
    run_command([&] {
      MicroMacroJob job = load_micromacro_job(options->job_file);
      if (options->parallel > 0) job.parallel_runs = options->parallel;
      if (options->particles > 0) job.base.specimen.particle_count = static_cast<std::size_t>(options->particles);
      if (!options->engine.empty() && options->engine != job.engine) {
        job.engine = options->engine;
        job.run_dir += "-" + job.engine;
      }
      const MicroMacroStudy study = run_micromacro_study(job, [](const std::string& line) { std::cerr << line << "\n"; });
      write_micromacro_files(study);
      const auto plots = plot_micromacro_study(study);
      std::cout << format_micromacro_study(study);
      std::cout << fmt::format("written to {} (micromacro.json, micromacro_table.csv, curves/, {} plots; ParaView frames in "
                               "cases/<case>/{}vtk/particles.pvd)\n",
                               job.run_dir.string(), plots.size(), job.engine == "liggghts" ? "liggghts/" : "");
      set_exit_code(study.failed == 0 ? 0 : 1);
    }, 1);
  });
}

}  // namespace graincal::cli
