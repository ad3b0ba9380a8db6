#include "commands.hpp"

#include <iostream>

#include "core/error.hpp"

namespace graincal::cli {
namespace {
int g_exit_code = 0;
}
int exit_code() { return g_exit_code; }
void set_exit_code(int code) { g_exit_code = code; }

void run_command(const std::function<void()>& body, int other_error_code) {
  try {
    body();
  } catch (const ConfigError& e) {
    std::cerr << "error: " << e.what() << "\n";
    set_exit_code(2);
  } catch (const std::exception& e) {
    if (other_error_code == 0) throw;
    std::cerr << "error: " << e.what() << "\n";
    set_exit_code(other_error_code);
  }
}

// One line per subcommand file.
void register_fit(CLI::App& app);
void register_synth(CLI::App& app);
void register_run(CLI::App& app);
void register_crosscheck(CLI::App& app);
void register_sensitivity(CLI::App& app);
void register_diagnose(CLI::App& app);
void register_init(CLI::App& app);
void register_ratecheck(CLI::App& app);

void register_all(CLI::App& app) {
  register_init(app);
  register_fit(app);
  register_synth(app);
  register_run(app);
  register_ratecheck(app);
  register_crosscheck(app);
  register_sensitivity(app);
  register_diagnose(app);
}
}  // namespace graincal::cli
