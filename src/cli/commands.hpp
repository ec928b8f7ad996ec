// The subcommands of the cylpack command; each file in src/cli/ registers one.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace cylpack::cli {

// The exit status of every command (DESIGN.md): 0 success, 1 a run that failed, 2 a usage or
// input error (a bad option, config, case, sweep or input file, or a run directory that cannot
// be used).
inline constexpr int exit_run_failed = 1;
inline constexpr int exit_input_error = 2;

// Where the value of a config key came from, for a message: "--set key=value" for the last --set
// of it, else the case file's path, else "the default config".
std::string config_origin(std::string_view key, const std::string& case_file,
                          const std::vector<std::string>& overrides);

// Each adds its subcommand to app; when that subcommand runs, its exit status goes to exit_code.
void add_contact_command(CLI::App& app, int& exit_code);
void add_config_command(CLI::App& app, int& exit_code);
void add_pour_command(CLI::App& app, int& exit_code);
void add_exclvol_command(CLI::App& app, int& exit_code);
void add_analyze_command(CLI::App& app, int& exit_code);
void add_report_command(CLI::App& app, int& exit_code);

// For `cylpack pour` (src/cli/report_command.cpp): the analysis of a run directory when
// analysis.json is missing or older than the run's files (or always, with force). status 0:
// current or written; 1: a file cannot be written (a full disk; none of the analysis is left);
// 2: the run cannot be read; 3: it cannot be analysed (a bed too low for the default slab).
// reason says why; messages to err begin with command.
struct AnalysisOutcome {
    int status = 0;
    std::string reason;
};
AnalysisOutcome ensure_analysis(const std::filesystem::path& run, bool force, std::ostream& out,
                                std::ostream& err, std::string_view command = "cylpack report");

// The analysis as needed, then tools/report.py into run/report/. Returns the exit status of
// `cylpack report`: 0 written (a missing matplotlib, povray or analysis only warns), 1 the
// report script failed or cannot be found or a file cannot be written, 2 the run cannot be read.
struct ReportSettings {
    bool render = true;              // false: POV-Ray scenes without renders
    bool analyse = true;             // false: report on what analysis files there are
    bool reanalyze = false;          // run the analysis even when analysis.json is current
    std::vector<std::string> notes;  // lines for the top of index.html
};
int make_report(const std::filesystem::path& run, const ReportSettings& settings, std::ostream& out,
                std::ostream& err);

void add_sweep_command(CLI::App& app, int& exit_code);
void add_export_command(CLI::App& app, int& exit_code);

// `--threads N` on a command whose parallel work runs on OpenMP's default team (analyze, report):
// a positive N sets that team as the command line is parsed; 0 keeps OpenMP's default
// (OMP_NUM_THREADS, else every core). The numbers are the same for any count.
void add_openmp_threads_option(CLI::App& command);

}  // namespace cylpack::cli
