// Planning of `cylpack sweep`: the sweep file, the list of cases with their seeds and run
// directories, and the split of the cores into concurrent cases and threads per case. Pure
// planning: nothing here starts a process or writes a file.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "io/config.hpp"

namespace cylpack::sweep {

// The paper's aspect ratios L/D (section 3 and Figs. 4-14), dense near 1.0 to resolve the cusp.
inline constexpr std::array<double, 22> paper_aspect_ratios{
    0.15, 0.25, 0.375, 0.5, 0.625, 0.75, 0.875, 0.9, 0.95, 1.0, 1.05,
    1.1,  1.25, 1.5,   2.0, 2.5,   3.0,  3.5,   4.0, 4.5,  5.0, 5.5};

// Every problem found while reading or planning a sweep; what() lists them, one per line, each
// naming where it comes from (file:line:column, or the command-line option).
class SweepError : public std::runtime_error {
  public:
    explicit SweepError(std::vector<std::string> problems);
    const std::vector<std::string>& problems() const { return problems_; }

  private:
    std::vector<std::string> problems_;
};

// A value and where it was given ("sweep.toml:4:18", "--aspect-ratios").
template <class T>
struct Given {
    T value{};
    std::string origin;
};

// What a sweep file says; absent fields take the command line's or the defaults. The format:
//
//   [sweep]
//   base = "case.toml"              # the base case file, relative to this file (default Table 2)
//   aspect_ratios = [0.5, 1.0, 2.0] # default: the paper's 22
//   replicas = 3                    # independent packings per L/D (seeds from `seed`)
//   seed = 1                        # base seed (default: run.seed of the base config)
//   jobs = 2                        # cases at once (default: cores / threads)
//   threads = 1                     # threads per case (default: cores / jobs)
//   out = "runs/sweep"              # sweep directory, relative to the working directory
//   report = true                   # draw DIR/report/ at the end
//
//   [set]                           # config keys for every case, as `--set` takes them
//   particles.count = 2000
//   box.width_x = 0.1
struct SweepFile {
    std::optional<Given<std::filesystem::path>> base;
    std::optional<Given<std::vector<double>>> aspect_ratios;
    std::optional<Given<std::int64_t>> replicas, seed, jobs, threads;
    std::optional<Given<std::string>> out;
    std::optional<Given<bool>> report;
    std::vector<Given<std::string>> overrides;  // [set] as "key=value", in file order
};

// Parses a sweep file's text; `folder` resolves a relative `base`. Throws SweepError naming
// source_name, line, column and key of every problem (unknown keys with a suggestion, wrong
// types, values out of range, TOML syntax).
SweepFile parse_sweep_file(std::string_view text, std::string_view source_name,
                           const std::filesystem::path& folder);
SweepFile load_sweep_file(const std::filesystem::path& path);

// "0.15,0.25, 1" -> {0.15, 0.25, 1.0}: positive finite numbers, no duplicates. Throws SweepError
// naming `origin` and the offending item.
std::vector<double> parse_aspect_ratio_list(std::string_view text, std::string_view origin);

// Replica 0 keeps the base seed, so a one-replica sweep reproduces `cylpack pour --seed S`;
// replica k > 0 takes a splitmix64 hash of (base seed, k), kept below 2^31 so that it reads well
// and fits every consumer. The same for every L/D: neighbouring aspect ratios then share their
// random insertion stream, which lowers the noise of differences along a curve.
std::int64_t replica_seed(std::int64_t base_seed, int replica);

// Shortest text that reads back to the same double, with ".0" on whole numbers: 0.15, 1.0, 5.5.
std::string format_aspect_ratio(double aspect_ratio);

// "ar0.15" for replica 0, "ar0.15_r2" for replica 2: adding replicas to a finished one-replica
// sweep keeps its runs as replica 0.
std::string case_name(double aspect_ratio, int replica);

// How many cases run at once and with how many threads each.
struct ParallelSplit {
    int jobs = 1;
    int threads = 1;
    bool oversubscribed = false;  // jobs x threads > cores (only when both were asked for)
};

// Defaults use every core without oversubscribing: neither given -> as many concurrent cases as
// cores (cases scale perfectly, threads within a case do not), capped at the cases to run, and
// the cores left over as threads per case; one given -> the other is cores / it (at least 1).
ParallelSplit split_cores(int cores, int cases_to_run, std::optional<int> jobs,
                          std::optional<int> threads);

// Everything that decides the cases.
struct SweepSettings {
    std::optional<std::filesystem::path> base;  // base case file; none = the defaults
    std::string base_origin;                    // where base was named, for messages
    std::vector<double> aspect_ratios{paper_aspect_ratios.begin(), paper_aspect_ratios.end()};
    std::string aspect_ratios_origin = "the default list";
    int replicas = 1;
    int first_replica = 0;                      // cases of replicas first_replica..replicas-1
    std::optional<std::int64_t> base_seed;      // none = run.seed of the base config
    std::vector<Given<std::string>> overrides;  // for every case, in order
};

struct SweepCase {
    double aspect_ratio = 1.0;
    int replica = 0;
    std::int64_t seed = 0;
    std::string name;                    // run directory under the sweep directory
    std::vector<std::string> overrides;  // what `cylpack pour BASE` gets as --set, in order
    Config config;                       // the case's resolved config (output.directory empty)
    double time_step = 0.0;              // s, the one pour will choose
    double cost = 0.0;                   // N / time_step: the relative work, for order and ETA
};

struct SweepPlan {
    std::optional<std::filesystem::path> base;
    std::int64_t base_seed = 0;
    int replicas = 1;
    std::vector<SweepCase> cases;  // by aspect ratio as listed, then replica
};

// Resolves and validates every case (load_config on base + overrides + L/D + seed, and the time
// step pour will take). Throws SweepError naming the origin of each problem; keys the sweep sets
// itself (particles.aspect_ratio, run.seed, run.threads, output.directory) are refused in the
// overrides with the option to use instead.
SweepPlan plan_sweep(const SweepSettings& settings);

// The case that replica `replica` of `aspect_ratio` is in a sweep of these settings with enough
// replicas (its seed, name and config): what a replica found on disk beyond the planned ones must
// match to be counted. Throws SweepError as plan_sweep.
SweepCase plan_replica(SweepSettings settings, double aspect_ratio, int replica);

// Each key whose value differs between two configs, as "key: <a> vs <b>", leaving out the keys
// that do not change a packing (run.max_time, run.max_steps, run.threads,
// run.checkpoint_interval, output.*).
std::vector<std::string> physics_differences(const Config& a, const Config& b);

}  // namespace cylpack::sweep
