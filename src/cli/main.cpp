// Entry point of the cylpack command: parses the command line and runs one subcommand.
#include <CLI/CLI.hpp>
#include <iostream>
#include <new>
#include <string>

#include "cli/commands.hpp"
#include "io/source_revision.hpp"

int main(int argc, char** argv) {
    CLI::App app{"cylpack " CYLPACK_VERSION
                 ": discrete element simulation of flat-ended cylindrical particles"};
    app.set_version_flag("--version", std::string("cylpack " CYLPACK_VERSION ", source revision ") +
                                          cylpack::source_revision());
    app.require_subcommand(1);
    int exit_code = 0;
    cylpack::cli::add_contact_command(app, exit_code);
    cylpack::cli::add_config_command(app, exit_code);
    cylpack::cli::add_pour_command(app, exit_code);
    cylpack::cli::add_exclvol_command(app, exit_code);
    cylpack::cli::add_analyze_command(app, exit_code);
    cylpack::cli::add_report_command(app, exit_code);
    cylpack::cli::add_sweep_command(app, exit_code);
    cylpack::cli::add_export_command(app, exit_code);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& error) {
        // CLI11 prints the message (or the help); every usage error exits with 2 (DESIGN.md).
        return app.exit(error) == 0 ? 0 : 2;
    } catch (const std::bad_alloc&) {
        // A command that ran out of memory fails as a run (1), with a line instead of an abort.
        std::cerr << "cylpack: out of memory (std::bad_alloc); the command stopped\n";
        return 1;
    }
    return exit_code;
}
