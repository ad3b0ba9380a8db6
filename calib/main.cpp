// calib: the graincal command line. Each subcommand lives in its own file and registers here.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"graincal: calibrate DEM micro-parameters of grains from oedometer tests"};
  app.require_subcommand(1);
  graincal::cli::register_all(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return graincal::cli::exit_code();
}
