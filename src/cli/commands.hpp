// The subcommands of the cylpack command; each file in src/cli/ registers one.
#pragma once

#include <CLI/CLI.hpp>

namespace cylpack::cli {

// Each adds its subcommand to app; when that subcommand runs, its exit status goes to exit_code.
void add_contact_command(CLI::App& app, int& exit_code);
void add_config_command(CLI::App& app, int& exit_code);
void add_pour_command(CLI::App& app, int& exit_code);
void add_exclvol_command(CLI::App& app, int& exit_code);
void add_analyze_command(CLI::App& app, int& exit_code);
void add_sweep_command(CLI::App& app, int& exit_code);

}  // namespace cylpack::cli
