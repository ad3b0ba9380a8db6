// calib init FILES... --material NAME: a calibration job from a lot's Bluehill exports.
#include <fstream>
#include <iostream>

#include <fmt/format.h>

#include "commands.hpp"
#include "core/error.hpp"
#include "io/instron.hpp"
#include "study/job_init.hpp"

namespace graincal::cli {

void register_init(CLI::App& app) {
  struct Options {
    JobInitOptions init;
    std::vector<std::string> files;
    std::vector<double> radius_mm;
    std::string out = "job.toml";
    bool force = false;
  };
  auto options = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("init", "write a calibration job from a lot's Bluehill exports (one file per specimen)");
  cmd->add_option("files", options->files,
                  "Bluehill CSV exports of one lot, or a folder of them (its .csv files in natural order)")
      ->required()
      ->check(CLI::ExistingPath);
  cmd->add_option("--material", options->init.material, "material file, or a bundled name (sunflower, pea, wheat)")->required();
  cmd->add_option("--radius-mm", options->radius_mm, "grain sizes: equal-volume sphere radii in mm")->required();
  cmd->add_option("--mass-fraction", options->init.mass_fraction, "mass fraction of each radius (default: equal)");
  cmd->add_option("--name", options->init.name, "the job's name (default: <material>-<first file>)");
  cmd->add_option("--blank", options->init.blank_test, "a blank run (piston on the empty base) to subtract the frame's travel")
      ->check(CLI::ExistingFile);
  cmd->add_option("--fill", options->init.fill,
                  "how the lab filled: mass (each specimen's weighed mass poured in, the default) or levelled (filled "
                  "and levelled at the fill height)");
  cmd->add_option("--header", options->init.header_lines,
                  "a header line the exports lack, for every export: --header \"Fill height=80 mm\" (repeat it)");
  cmd->add_option("--fill-mass", options->init.fill_masses,
                  "each specimen's weighed mass, one per export in their order (\"262.4 g\"), where the headers give none");
  cmd->add_option("--out", options->out, "the job file to write");
  cmd->add_flag("--force", options->force, "overwrite an existing job file");
  cmd->callback([options] {
    run_command([&] {
      JobInitOptions init = options->init;
      init.measurements = lot_export_files({options->files.begin(), options->files.end()});
      for (double r : options->radius_mm) init.radius_m.push_back(r * 1e-3);
      init.job_file = options->out;
      if (std::filesystem::exists(init.job_file) && !options->force)
        throw ConfigError(fmt::format("{}: exists; give --force to overwrite it", options->out));
      const JobInit job = init_job(init);
      std::ofstream(init.job_file) << job.job_text;
      std::cout << fmt::format("wrote {} ({} specimens)\n", options->out, init.measurements.size());
      for (const auto& note : job.notes) std::cout << "  note: " << note << "\n";
      std::cout << fmt::format("next: calib fit {}\n", options->out);
    });
  });
}

}  // namespace graincal::cli
