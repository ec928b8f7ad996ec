// `cylpack analyze RUN`: every measure of the paper's section 4 into RUN/analysis.json and CSVs.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "analysis/analyze_run.hpp"
#include "cli/commands.hpp"
#include "io/run_reader.hpp"

namespace cylpack::cli {
namespace {

constexpr const char* help_footer = R"(
Reads RUN/config.toml, RUN/packing.csv and RUN/contacts.csv (DESIGN.md run directory) and writes,
each atomically (temporary file and rename):
  analysis.json             every scalar and small array; units in the key names and a "units" block
  density_profile.csv       z_m,density                       (solid fraction in bins of d_p/4)
  rdf.csv, rdf_local.csv    r_over_min_dl,g,pairs             (bin 0.02 d_p; local: finer, narrowed)
  theta_z_hist.csv          theta_deg_low,theta_deg_high,count,fraction   (slab; signed theta_z)
  theta_z_hist_bottom.csv   the same for the bottom layer
  abs_theta_z_hist.csv, abs_theta_z_hist_bottom.csv
                            abs_theta_deg_low,abs_theta_deg_high,count,fraction,density_per_deg
  coordination_hist.csv     cn,count,fraction                 (slab particles)
  scenario_fractions.csv    scenario,count,fraction,part_of   (contact points in the slab)
  stack_sizes.csv           delta_cr_over_r,size,count        (delta_cr = 0.05, 0.1, 0.15 R)
  force_pdf_linear.csv, force_pdf_log.csv
                            f_over_mean_low,f_over_mean_high,f_over_mean_centre,count,fraction,
                            probability_density               (slab, inter-particle contacts)
  force_profile.csv         z_low_m,z_high_m,z_centre_m,contact_count,mean_force_N  (whole bed)
  excluded_volume_curves.csv  aspect_ratio and V_ex/V_p of eqs. 7a-c, sphericity (L/D 0.1..10)
  particle_measures.csv     id,x_m,y_m,z_m,ax,ay,az,R_m,L_m,theta_z_deg,cn,in_slab,bottom_layer,
                            stack_0.05,stack_0.1,stack_0.15   (stack index or -1; for pictures)
The slab runs from 2 d_p to H_max - 2 d_p (H_max: top of the highest particle minus d_p) unless
--slab-bottom/--slab-top say otherwise. Errors (missing files, bad headers, malformed numbers,
unknown scenario labels, ids out of range) name file, line and column, and a contacts.csv whose
rows are not the pair_contacts and wall_contacts of RUN/summary.json (a file cut short) names the
counts expected and found; the exit status is 2. A file that cannot be written (a full disk) is
exit status 1, and none of the analysis's files is left (each goes through a .tmp and a rename).
)";

struct AnalyzeArguments {
    std::string run;
    std::optional<double> slab_bottom, slab_top;
    analysis::AnalysisOptions options;
};

int run_analyze(AnalyzeArguments arguments) {
    const auto start = std::chrono::steady_clock::now();
    io::RunData run;
    try {
        run = io::read_run(arguments.run);
    } catch (const io::RunReadError& e) {
        for (const auto& problem : e.problems())
            std::cerr << "cylpack analyze: " << problem << '\n';
        return 2;
    }
    const auto read_done = std::chrono::steady_clock::now();
    arguments.options.slab_bottom = arguments.slab_bottom;
    arguments.options.slab_top = arguments.slab_top;
    analysis::RunAnalysis result;
    try {
        result = analysis::analyze_run(run, arguments.options);
    } catch (const std::invalid_argument& e) {
        std::cerr << "cylpack analyze: " << arguments.run << ": cannot analyse: " << e.what()
                  << '\n';
        return 2;
    }
    std::vector<std::string> written;
    try {
        written = analysis::write_analysis(run.directory, result);
    } catch (const std::exception& e) {
        // A file that cannot be written (a full disk) fails the run, not its input; none of the
        // analysis is left (write_analysis).
        std::cerr << "cylpack analyze: " << e.what() << '\n';
        return 1;
    }
    const auto end = std::chrono::steady_clock::now();
    const auto seconds = [](auto a, auto b) {
        return std::chrono::duration<double>(b - a).count();
    };
    std::cout << "cylpack analyze: " << arguments.run << '\n' << analysis::analysis_summary(result);
    char timing[160];
    std::snprintf(timing, sizeof timing,
                  "  %-28s %.3f s (read %.3f s, analyse %.3f s, write %.3f s)\n", "total time",
                  seconds(start, end), seconds(start, read_done), result.analysis_seconds,
                  seconds(read_done, end) - result.analysis_seconds);
    std::cout << timing << "  wrote " << written.size() << " files:";
    for (const auto& name : written) std::cout << ' ' << name;
    std::cout << '\n';
    return 0;
}

}  // namespace

void add_analyze_command(CLI::App& app, int& exit_code) {
    auto* command = app.add_subcommand(
        "analyze", "Packing structure of a run (section 4 of the paper) into analysis.json + CSVs");
    auto arguments = std::make_shared<AnalyzeArguments>();
    command
        ->add_option("run", arguments->run,
                     "Run directory (config.toml, packing.csv, contacts.csv)")
        ->required();
    command->add_option("--slab-bottom", arguments->slab_bottom,
                        "Lower bound of the sampled slab, m (default 2 d_p)");
    command->add_option("--slab-top", arguments->slab_top,
                        "Upper bound of the sampled slab, m (default H_max - 2 d_p)");
    command->add_option("--local-rdf-min", arguments->options.local_rdf_min_units,
                        "Local RDF from this r, in units of min(D, L) (default 0.5)");
    command->add_option(
        "--local-rdf-max", arguments->options.local_rdf_max_units,
        "Local RDF up to this r, in units of min(D, L) (default max(D,L)/min(D,L) + 0.5)");
    command
        ->add_option("--local-rdf-bin", arguments->options.local_rdf_bin_over_dp,
                     "Local RDF bin width in units of d_p (default 0.005)")
        ->check(CLI::PositiveNumber);
    add_openmp_threads_option(*command);
    command->footer(help_footer);
    command->callback([&exit_code, arguments] { exit_code = run_analyze(*arguments); });
}

}  // namespace cylpack::cli
