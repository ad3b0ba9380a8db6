// calib rev job.toml: the pea REV study, a thickness series of cuboid-chamber tests on several
// packing seeds each, and the thickness above which nothing depends on it (study/rev_study.hpp).
#include <iostream>

#include <fmt/format.h>

#include "commands.hpp"
#include "core/error.hpp"
#include "io/rev_job.hpp"
#include "report/rev_plots.hpp"
#include "study/rev_study.hpp"

namespace graincal::cli {

void register_rev(CLI::App& app) {
  struct Options {
    std::string job_file, engine;
    int parallel = 0;
    std::vector<double> thicknesses_mm;
    std::vector<std::uint32_t> seeds;
  };
  auto options = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("rev",
                                 "cuboid-chamber tests over a thickness series (the pea REV study, native kernel): porosity, "
                                 "E, k_x, k_y per thickness with seed scatter, and the representative thickness");
  cmd->add_option("job", options->job_file, "REV job (TOML), e.g. data/examples/pea_rev/job.toml")->required()->check(CLI::ExistingFile);
  cmd->add_option("--engine", options->engine, "override the job's engine: native or liggghts");
  cmd->add_option("--parallel", options->parallel, "simulations at once (default: the job's parallel_runs)");
  cmd->add_option("--thicknesses-mm", options->thicknesses_mm, "override the job's thickness series (mm)")->delimiter(',');
  cmd->add_option("--seeds", options->seeds, "override the job's packing seeds")->delimiter(',');
  cmd->callback([options] {
    run_command([&] {
      RevJob job = load_rev_job(options->job_file);
      if (options->parallel > 0) job.parallel_runs = options->parallel;
      if (!options->engine.empty()) job.engine = options->engine;
      if (!options->thicknesses_mm.empty()) {
        job.thicknesses_m.clear();
        for (double t : options->thicknesses_mm) job.thicknesses_m.push_back(1e-3 * t);
        std::sort(job.thicknesses_m.begin(), job.thicknesses_m.end());
        for (double t : job.thicknesses_m)
          if (!(t > 2 * job.base.sizes.max_radius_m()))
            throw ConfigError(fmt::format("--thicknesses-mm: {:g} mm does not take a grain of {:g} mm", 1e3 * t,
                                          2e3 * job.base.sizes.max_radius_m()));
      }
      if (!options->seeds.empty()) job.packing_seeds = options->seeds;
      if (job.packing_seeds.size() < 2) throw ConfigError("--seeds: the REV test needs at least two packing seeds");
      const RevStudy study =
          run_rev_study(job, make_chamber_runner(job.engine), [](const std::string& line) { std::cerr << line << "\n"; });
      write_rev_files(study);
      const auto plots = plot_rev_study(study);
      std::cout << format_rev_study(study);
      std::cout << fmt::format("written to {} (rev.json, rev_table.csv, rev_runs.csv, curves/, profiles/, {} plots{})\n",
                               job.run_dir.string(), plots.size(),
                               job.engine == "native" ? "; ParaView frames in rev/<run>/vtk/particles.pvd" : "");
      set_exit_code(study.failed == 0 ? 0 : 1);
    }, 1);
  });
}

}  // namespace graincal::cli
