// What `cylpack sweep` finds in a case's run directory (done, to analyse, to resume, to start),
// and the aggregation of the cases' analysis.json and summary.json into the sweep's tables.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "io/config.hpp"

namespace cylpack::sweep {

enum class CaseState {
    fresh,    // nothing to keep: `pour BASE --out DIR`
    resume,   // checkpoint.bin but no summary.json: `pour --resume DIR`
    analyze,  // summary.json complete, analysis.json missing or incomplete: `analyze DIR`
    done,     // summary.json and analysis.json complete: kept as it is
    failed,   // summary.json says the run stopped on an error (a rerun would repeat it)
};
const char* case_state_name(CaseState state);  // "fresh", "resume", "analyze", "done", "failed"

struct CaseInspection {
    CaseState state = CaseState::fresh;
    std::string settle_reason;  // from summary.json, when there is one
    std::string detail;         // the error of a failed case
    // Non-empty when the directory holds a run of another config: "key: there vs planned".
    std::vector<std::string> config_differences;
    // From a complete summary.json: the pour's wall time, first run and every --resume together,
    // times its threads (0 when summary.json lacks them or its wall time misses an earlier run).
    double core_seconds = 0.0;
};

// What the sweep's ETA knows of one case.
struct EtaCase {
    double cost = 0.0;           // N / time step: the relative work (SweepCase::cost)
    bool left = false;           // still to run (not done, not failed)
    bool finished_here = false;  // finished in this invocation, in wall_seconds
    bool fresh_here = false;     // ... and started from nothing in it (no checkpoint)
    double wall_seconds = 0.0;
    double core_seconds = 0.0;  // from an earlier invocation's summary.json (CaseInspection)
};

// Seconds to the end of a sweep of `jobs` concurrent cases of `threads` threads each: the cost
// left times the seconds per unit of cost of, in this order of preference, the cases this
// invocation ran from nothing, any it finished (resumed ones included), or the cases done
// before it (their core-seconds over `threads`: an estimate that assumes the threads scale
// perfectly), over the jobs. 0 with nothing left; NaN when no case gives a rate.
double estimate_seconds_left(const std::vector<EtaCase>& cases, int jobs, int threads);

// Replicas of one L/D found in a sweep directory beyond the planned ones: the indices k >=
// planned_replicas, ascending, of the subdirectories named case_name(aspect_ratio, k) (e.g. an
// earlier `--replicas 3` at a few L/D in the directory of a one-replica sweep). Nothing else is
// checked; an absent directory has none.
std::vector<int> replicas_beyond_plan(const std::filesystem::path& sweep_directory,
                                      double aspect_ratio, int planned_replicas);

// Reads directory/summary.json, analysis.json, checkpoint.bin and config.toml. A summary.json
// or analysis.json that does not parse counts as absent (they are written atomically, so that
// means a foreign or damaged file; the step that writes it runs again).
CaseInspection inspect_case(const std::filesystem::path& directory, const Config& planned);

// Every number of a JSON document as ("a.b.c", value), in document order: booleans as 0/1,
// strings, nulls and arrays of numbers left out (the curves have their own CSV files); an array
// of objects is walked with the element's "delta_cr_over_R" (stacks) or its index in the name:
// "stacks.delta_cr_0.1R.stack_count". Keys under "units" and "run.directory" are skipped.
std::vector<std::pair<std::string, double>> flatten_scalars(const nlohmann::ordered_json& json,
                                                            const std::string& prefix = "");

// One finished case's scalars: a done case's numbers, or a failed case's state and failure.
struct CaseScalars {
    std::string name;
    double aspect_ratio = 0.0;
    int replica = 0;
    std::int64_t seed = 0;
    std::string settle_reason;
    std::string source_revision;  // of the binary that wrote summary.json; empty before dd7482d
    std::string state = "done";   // case_state_name: "done", or "failed" (no values then)
    std::string failure;          // why a failed case failed
    std::vector<std::pair<std::string, double>> values;  // analysis.json, then "pour.*" (summary)
};

// analysis.json and summary.json of a done case directory.
CaseScalars read_case_scalars(const std::filesystem::path& directory, double aspect_ratio,
                              int replica, std::int64_t seed);

// A failed case, state "failed": its name, settle reason and source revision (from its
// summary.json where there is one), the failure as given, and no values.
CaseScalars failed_case_scalars(const std::filesystem::path& directory, double aspect_ratio,
                                int replica, std::int64_t seed, std::string failure);

// Mean and sample standard deviation (n - 1; NaN for n < 2) of the finite values.
struct Spread {
    int n = 0;
    double mean = 0.0;
    double standard_deviation = 0.0;
};
Spread spread(const std::vector<double>& values);

// sweep.csv: one row per aspect ratio (ascending) of any case, done or failed; columns
// aspect_ratio, cases (the done ones, which the numbers are over), settled, failed (the failed
// ones, named in sweep_cases.csv), then per quantity `<key>.mean`, `<key>.std`, `<key>.n`
// (quantities in first-seen order; an empty field where no case has the quantity, or std with
// n < 2).
std::string sweep_csv(const std::vector<CaseScalars>& cases);

// sweep_cases.csv: one row per case, done or failed, every quantity raw (columns name,
// aspect_ratio, replica, seed, settle_reason, source_revision, state, failure, then the keys).
std::string sweep_cases_csv(const std::vector<CaseScalars>& cases);

}  // namespace cylpack::sweep
