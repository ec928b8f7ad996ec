// Entry point of the cylpack command: parses the command line and runs one subcommand.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <new>
#include <string>
#include <string_view>

#include "cli/commands.hpp"
#include "io/source_revision.hpp"

namespace {

// The names of app's subcommands, comma-separated, in the order of --help.
std::string command_names(CLI::App& app) {
    std::string names;
    for (const CLI::App* command : app.get_subcommands({})) {
        if (!names.empty()) names += ", ";
        names += command->get_name();
    }
    return names;
}

// Whether the first argument names no subcommand: CLI11 would say only "A subcommand is
// required" (or that the argument was not expected), without naming it.
bool names_no_command(CLI::App& app, int argc, char** argv) {
    if (argc < 2) return false;
    const std::string_view first = argv[1];
    if (first.empty() || first.front() == '-') return false;
    for (const CLI::App* command : app.get_subcommands({}))
        if (command->check_name(std::string(first))) return false;
    return true;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"cylpack " CYLPACK_VERSION
                 ": discrete element simulation of flat-ended cylindrical particles"};
    app.set_version_flag("--version", std::string("cylpack " CYLPACK_VERSION ", source revision ") +
                                          cylpack::source_revision());
    app.require_subcommand(1);
    app.footer(
        "Exit status of every command: 0 success, 1 a run that failed, 2 a usage or input error "
        "(a bad option, config, case, sweep or input file, or a run directory that cannot be "
        "used). `cylpack COMMAND --help` for a command's options.");
    int exit_code = 0;
    cylpack::cli::add_contact_command(app, exit_code);
    cylpack::cli::add_config_command(app, exit_code);
    cylpack::cli::add_pour_command(app, exit_code);
    cylpack::cli::add_exclvol_command(app, exit_code);
    cylpack::cli::add_analyze_command(app, exit_code);
    cylpack::cli::add_report_command(app, exit_code);
    cylpack::cli::add_sweep_command(app, exit_code);
    cylpack::cli::add_export_command(app, exit_code);
    if (names_no_command(app, argc, argv)) {
        std::cerr << "cylpack: '" << argv[1] << "' is not a command; the commands are "
                  << command_names(app) << " (`cylpack --help` says what each does)\n";
        return cylpack::cli::exit_input_error;
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& error) {
        // CLI11 prints the message (or the help or version); every usage error exits with 2
        // (DESIGN.md), never one of CLI11's own codes.
        const int status = app.exit(error);
        if (status != 0 && error.get_name() == "RequiredError" && app.get_subcommands().empty())
            std::cerr << "The commands are " << command_names(app) << "\n";
        return status == 0 ? 0 : cylpack::cli::exit_input_error;
    } catch (const std::bad_alloc&) {
        // A command that ran out of memory fails as a run (1), with a line instead of an abort.
        std::cerr << "cylpack: out of memory (std::bad_alloc); the command stopped\n";
        return cylpack::cli::exit_run_failed;
    } catch (const std::exception& e) {
        // Whatever a command let escape is a run that failed, with its message, not an abort.
        std::cerr << "cylpack: " << e.what() << "\n";
        return cylpack::cli::exit_run_failed;
    }
    return exit_code;
}
