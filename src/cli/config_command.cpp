// `cylpack config`: prints the default configuration, or a case file resolved and validated, or
// the reference of every key as Markdown (docs/config.md).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "engine/simulation.hpp"
#include "io/config.hpp"
#include "io/simulation_config.hpp"

namespace cylpack::cli {
namespace {

struct ConfigOptions {
    std::string case_file;
    std::vector<std::string> overrides;
    std::string output;
    bool markdown = false;
};

int run_config(const ConfigOptions& options) {
    std::string text;
    try {
        if (options.markdown) {
            text = config_reference_markdown();
        } else {
            const std::optional<std::filesystem::path> file =
                options.case_file.empty() ? std::nullopt
                                          : std::optional<std::filesystem::path>(options.case_file);
            const Config config = load_config(file, options.overrides);
            // The time step is judged against the config's impacts, as pour judges it, so that a
            // config said to be valid is one that pour runs.
            choose_time_step(config);
            text = to_toml(config);
        }
    } catch (const ConfigError& error) {
        std::cerr << "cylpack config: " << error.what() << "\n";
        return exit_input_error;
    } catch (const SetupError& error) {
        std::cerr << "cylpack config: "
                  << config_origin("run.time_step", options.case_file, options.overrides) << ": "
                  << error.what() << "\n";
        return exit_input_error;
    }
    if (options.output.empty()) {
        std::cout << text;
        return std::cout ? 0 : 1;
    }
    std::ofstream stream(options.output, std::ios::binary);
    stream << text;
    if (!stream.flush()) {
        std::cerr << "cylpack config: cannot write " << options.output << "\n";
        return 1;
    }
    return 0;
}

}  // namespace

std::string config_origin(std::string_view key, const std::string& case_file,
                          const std::vector<std::string>& overrides) {
    for (auto it = overrides.rbegin(); it != overrides.rend(); ++it)
        if (it->starts_with(key) && it->size() > key.size() && (*it)[key.size()] == '=')
            return "--set " + *it;
    return case_file.empty() ? "the default config" : case_file;
}

void add_config_command(CLI::App& app, int& exit_code) {
    auto options = std::make_shared<ConfigOptions>();
    auto* command = app.add_subcommand(
        "config",
        "Print the default configuration as commented TOML; with a case file or --set, print "
        "that configuration resolved and validated; with --markdown, the reference of every key "
        "(docs/config.md)");
    auto* case_file =
        command->add_option("case", options->case_file, "TOML case file to resolve and check");
    add_set_option(*command, options->overrides);
    command
        ->add_flag("--markdown", options->markdown,
                   "Print the reference of every key instead, as Markdown: by table, each key's "
                   "unit, default, allowed range and meaning (docs/config.md is this output: "
                   "cylpack config --markdown --output docs/config.md)")
        ->excludes(case_file)
        ->excludes("--set");
    command->add_option("-o,--output", options->output, "Write to FILE instead of standard output")
        ->type_name("FILE");
    command->callback([options, &exit_code] { exit_code = run_config(*options); });
}

}  // namespace cylpack::cli
