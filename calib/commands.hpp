#pragma once
#include <CLI/CLI.hpp>

namespace graincal::cli {
// Each subcommand file defines one register_* function; register_all calls them all.
void register_all(CLI::App& app);
// The exit code set by the subcommand that ran.
int exit_code();
void set_exit_code(int code);
}  // namespace graincal::cli
