#pragma once
#include <CLI/CLI.hpp>

#include <functional>

namespace graincal::cli {
// Each subcommand file defines one register_* function; register_all calls them all.
void register_all(CLI::App& app);
// The exit code set by the subcommand that ran.
int exit_code();
void set_exit_code(int code);
// Runs a subcommand's body. A configuration error prints "error: ..." and exits 2; any other
// exception does the same with other_error_code, or propagates when that is 0.
void run_command(const std::function<void()>& body, int other_error_code = 0);
}  // namespace graincal::cli
