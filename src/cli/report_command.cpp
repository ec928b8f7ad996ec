// `cylpack report RUN`: plots, rendered pictures and index.html of a run, by tools/report.py.
#include <omp.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/analyze_run.hpp"
#include "cli/commands.hpp"
#include "io/run_output.hpp"
#include "io/run_reader.hpp"

#ifndef CYLPACK_TOOLS_DIR
#define CYLPACK_TOOLS_DIR ""
#endif

namespace cylpack::cli {
namespace {

namespace fs = std::filesystem;

constexpr const char* help_footer = R"(
Writes RUN/report/: one PNG and SVG plot per measure (matplotlib), POV-Ray scenes (.pov) of the
bed and their renders (bed from the side and from below coloured by the axis angle, the stacks,
the force network), and index.html with all of it and a table of key numbers (relative links:
open it from a file browser). Runs the analysis first (as `cylpack analyze RUN`) when
analysis.json is missing or older than packing.csv or contacts.csv.

Needs python3 with matplotlib (Debian: apt-get install python3-matplotlib) and povray (Debian:
apt-get install povray); scripts/setup.sh installs both. Where one is missing the report says
what to install, makes the rest (scenes without renders, pictures without plots) and exits 0.
The scripts are found in $CYLPACK_TOOLS_DIR, next to the executable (../share/cylpack/tools,
tools/, ../tools) or in the source tree it was built from; the interpreter is $CYLPACK_PYTHON,
else the first of /usr/bin/python3 and python3 on the PATH that imports matplotlib.
Exit status: 0 report written (warnings on stderr), 1 the report script failed or a file could
not be written (the analysis's files are then all or none), 2 the run cannot be read.
)";

std::string shell_quote(const std::string& text) {
    std::string quoted = "'";
    for (char c : text) {
        if (c == '\'')
            quoted += "'\\''";
        else
            quoted += c;
    }
    return quoted + "'";
}

bool runs_quietly(const std::string& command) {
    const int status = std::system((command + " >/dev/null 2>&1").c_str());
    return status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

// The folder that holds report.py, or nothing.
std::optional<fs::path> find_tools() {
    std::vector<fs::path> candidates;
    if (const char* env = std::getenv("CYLPACK_TOOLS_DIR"); env && *env)
        candidates.emplace_back(env);
    std::error_code error;
    const fs::path executable = fs::read_symlink("/proc/self/exe", error);
    if (!error) {
        const fs::path bin = executable.parent_path();
        candidates.push_back(bin.parent_path() / "share" / "cylpack" / "tools");
        candidates.push_back(bin / "tools");
        candidates.push_back(bin.parent_path() / "tools");
    }
    if (*CYLPACK_TOOLS_DIR) candidates.emplace_back(CYLPACK_TOOLS_DIR);
    for (const fs::path& dir : candidates) {
        if (fs::is_regular_file(dir / "report.py", error)) return dir;
    }
    return std::nullopt;
}

struct Python {
    std::string command;  // shell-quoted interpreter; empty when there is none
    bool has_matplotlib = false;
};

Python find_python() {
    std::vector<std::string> candidates;
    if (const char* env = std::getenv("CYLPACK_PYTHON"); env && *env) candidates.emplace_back(env);
    candidates.emplace_back("/usr/bin/python3");
    candidates.emplace_back("python3");
    Python first_found;
    for (const std::string& candidate : candidates) {
        const std::string command =
            candidate.find('/') == std::string::npos ? candidate : shell_quote(candidate);
        if (!runs_quietly(command + " -c 'import sys; sys.exit(sys.version_info < (3, 8))'"))
            continue;
        if (runs_quietly(command + " -c 'import matplotlib'")) return {command, true};
        if (first_found.command.empty()) first_found = {command, false};
    }
    return first_found;
}

// Without Python: an index.html that lists the data, so that the run still has one.
void write_fallback_index(const fs::path& run, const std::vector<std::string>& notes) {
    std::string text =
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>cylpack "
        "report</title></head><body>\n<h1>cylpack report</h1>\n";
    for (const std::string& note : notes) text += "<p><b>" + note + "</b></p>\n";
    text += "<h2>Data</h2>\n<ul>\n";
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(run)) {
        const std::string name = entry.path().filename().string();
        const std::string ext = entry.path().extension().string();
        if (entry.is_regular_file() && (ext == ".csv" || ext == ".json" || ext == ".toml"))
            names.push_back(name);
    }
    std::sort(names.begin(), names.end());
    for (const std::string& name : names)
        text += "<li><a href=\"../" + name + "\">" + name + "</a></li>\n";
    text += "</ul>\n</body></html>\n";
    fs::create_directories(run / "report");
    io::write_file_atomic(run / "report" / "index.html", text);
}

bool older_than(const fs::path& file, const fs::path& other) {
    std::error_code error;
    const auto a = fs::last_write_time(file, error);
    if (error) return true;
    const auto b = fs::last_write_time(other, error);
    return !error && a < b;
}

}  // namespace

AnalysisOutcome ensure_analysis(const fs::path& run, bool force, std::ostream& out,
                                std::ostream& err, std::string_view command) {
    const std::string prefix = std::string(command) + ": ";
    const fs::path json = run / "analysis.json";
    const bool current = fs::exists(json) && fs::exists(run / "particle_measures.csv") &&
                         !older_than(json, run / "packing.csv") &&
                         !older_than(json, run / "contacts.csv");
    if (current && !force) return {0, ""};
    io::RunData data;
    try {
        data = io::read_run(run);
    } catch (const io::RunReadError& e) {
        for (const auto& problem : e.problems()) err << prefix << problem << '\n';
        return {2, "the run cannot be read"};
    }
    try {
        const analysis::RunAnalysis result = analysis::analyze_run(data);
        std::vector<std::string> written;
        try {
            written = analysis::write_analysis(run, result);
        } catch (const std::runtime_error& e) {
            // A file that cannot be written (a full disk): write_analysis has left none of
            // this analysis behind.
            const std::string reason = std::string("the analysis failed: ") + e.what();
            err << prefix << reason << '\n';
            return {1, reason};
        }
        out << "cylpack analyze: " << run.string() << '\n'
            << analysis::analysis_summary(result) << "  wrote " << written.size() << " files\n";
    } catch (const std::invalid_argument& e) {
        // A bed too low for the default slab: the pictures can still be made.
        std::error_code ignored;
        fs::remove(json, ignored);
        fs::remove(run / "particle_measures.csv", ignored);
        const std::string reason = std::string("cannot analyse: ") + e.what();
        err << prefix << "warning: " << run.string() << ": " << reason << '\n';
        return {3, reason};
    } catch (const std::exception& e) {
        err << prefix << e.what() << '\n';
        return {2, e.what()};
    }
    return {0, ""};
}

int make_report(const fs::path& run, const ReportSettings& settings, std::ostream& out,
                std::ostream& err) {
    if (!fs::is_directory(run)) {
        err << "cylpack report: " << run.string() << ": not a directory\n";
        return 2;
    }
    std::vector<std::string> notes = settings.notes;
    if (settings.analyse) {
        const AnalysisOutcome analysis = ensure_analysis(run, settings.reanalyze, out, err);
        if (analysis.status == 1 || analysis.status == 2) return analysis.status;
        if (analysis.status == 3)
            notes.push_back("The analysis could not be made: " + analysis.reason);
    }

    const Python python = find_python();
    if (python.command.empty()) {
        notes.push_back(
            "No python3 (3.8 or newer) was found, so there are no plots or pictures: "
            "install it with `apt-get install python3 python3-matplotlib povray` "
            "(Debian) and run `cylpack report` again.");
        err << "cylpack report: warning: " << notes.back() << '\n';
        write_fallback_index(run, notes);
        out << "cylpack report: wrote " << (run / "report" / "index.html").string()
            << " (data only)\n";
        return 0;
    }
    const std::optional<fs::path> tools = find_tools();
    if (!tools) {
        err << "cylpack report: tools/report.py not found (looked in $CYLPACK_TOOLS_DIR, next to "
               "the executable and in " CYLPACK_TOOLS_DIR
               "); set CYLPACK_TOOLS_DIR to the "
               "tools/ folder of the cylpack sources\n";
        return 1;
    }
    std::string command = python.command + " " + shell_quote((*tools / "report.py").string()) +
                          " " + shell_quote(run.string());
    if (!settings.render) command += " --no-render";
    for (const std::string& note : notes) command += " --note " + shell_quote(note);
    out.flush();
    err.flush();
    std::fflush(nullptr);
    const int status = std::system(command.c_str());
    // 2: a file of the run that report.py cannot read, named on stderr in one line by the script.
    if (status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == 2) return 2;
    if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        err << "cylpack report: " << (*tools / "report.py").string() << " failed (status "
            << (status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1) << ")\n";
        return 1;
    }
    return 0;
}

void add_openmp_threads_option(CLI::App& command) {
    command
        .add_option_function<int>(
            "--threads",
            [](int threads) {
                if (threads > 0) omp_set_num_threads(threads);
            },
            "Worker threads, 0 = OpenMP's default (OMP_NUM_THREADS, else all cores); the "
            "numbers are the same for any count")
        ->check(CLI::NonNegativeNumber);
}

void add_report_command(CLI::App& app, int& exit_code) {
    auto* command = app.add_subcommand(
        "report",
        "Plots and rendered pictures of a run (analysis first if needed) into RUN/report/");
    struct Arguments {
        std::string run;
        ReportSettings settings;
        bool no_render = false;
    };
    auto arguments = std::make_shared<Arguments>();
    command
        ->add_option("run", arguments->run,
                     "Run directory (config.toml, packing.csv, contacts.csv)")
        ->required();
    command->add_flag("--no-render", arguments->no_render,
                      "Write the POV-Ray scenes but do not render them");
    command->add_flag("--reanalyze", arguments->settings.reanalyze,
                      "Run the analysis again even when analysis.json is current");
    add_openmp_threads_option(*command);
    command->footer(help_footer);
    command->callback([&exit_code, arguments] {
        arguments->settings.render = !arguments->no_render;
        exit_code = make_report(arguments->run, arguments->settings, std::cout, std::cerr);
    });
}

}  // namespace cylpack::cli
