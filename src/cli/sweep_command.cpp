// `cylpack sweep`: one pour + analyze per aspect ratio (and replica), each as a child process of
// this binary, in parallel; resumes what an interrupted sweep left; aggregates into sweep.csv and
// draws DIR/report/ with tools/sweep_report.py.
#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "cli/commands.hpp"
#include "io/config.hpp"
#include "io/directory_lock.hpp"
#include "io/run_output.hpp"
#include "sweep/sweep_plan.hpp"
#include "sweep/sweep_results.hpp"

extern char** environ;

namespace cylpack::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using sweep::CaseState;

constexpr const char* help_footer = R"(
Every case is `cylpack pour [BASE] --set <SWEEP [set]> --set <--set> --set particles.aspect_ratio=X
--set run.seed=S --force --out DIR/<case>` then `cylpack analyze DIR/<case> --threads T`, run as child
processes of this binary (their output goes to DIR/<case>/sweep_child.log). Case directories are
ar<L/D> for replica 0 and ar<L/D>_r<k> for replica k; replica 0 takes the base seed, replica k a
hash of it.

Resume: run the same command again. A case whose summary.json and analysis.json are complete is
kept; one with summary.json only is analysed; one with checkpoint.bin but no summary.json is
continued with `pour --resume`; a case whose config.toml differs from the sweep's (a key that
changes the packing) stops the sweep before anything runs. A run that stopped on an error is
reported as failed and not rerun (delete its directory to try again).

Outputs in DIR: sweep.json (plan and state of every case, updated as cases finish), sweep.csv (one
row per L/D: the done cases, settled ones and failed ones, then every scalar of analysis.json and
summary.json ("pour.*") as .mean, .std (sample, n-1) and .n over the done replicas),
sweep_cases.csv (one row per case, a failed one with its state and failure and no numbers),
report/ (figures per paper figure and index.html, by tools/sweep_report.py; needs
python3-matplotlib).

Sweep file (all optional):
  [sweep]
  base = "case.toml"          # relative to the sweep file
  aspect_ratios = [0.5, 1.0]  # default: the paper's 22 values
  replicas = 3
  seed = 1                    # base seed (default run.seed of the base config)
  jobs = 2
  threads = 1
  out = "runs/sweep"
  report = true
  [set]
  particles.count = 2000      # any config key, as --set takes it
Command-line options override the file; --set adds to its [set].
Exit status: 0 all cases done, 1 a case failed, the sweep was interrupted or the tables could not
be written (the output says which), 2 a bad sweep file, option or sweep directory.
)";

struct SweepOptions {
    std::string sweep_file;
    std::string aspect_ratios;
    std::optional<int> replicas, jobs, threads;
    std::optional<std::int64_t> seed;
    std::string out;
    std::vector<std::string> overrides;
    bool no_report = false;
    bool dry_run = false;
};

volatile std::sig_atomic_t interrupted = 0;
extern "C" void on_interrupt(int) {
    interrupted = 1;
}

std::string format(const char* pattern, auto... values) {
    char buffer[512];
    std::snprintf(buffer, sizeof buffer, pattern, values...);
    return buffer;
}

std::string duration_text(double seconds) {
    if (!std::isfinite(seconds)) return "unknown";
    if (seconds < 90) return format("%.0f s", seconds);
    if (seconds < 5400) return format("%.0f min", seconds / 60);
    return format("%.0f h %02.0f min", std::floor(seconds / 3600), std::fmod(seconds, 3600) / 60);
}

int usable_cores() {
    cpu_set_t set;
    if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
    return std::max(1u, std::thread::hardware_concurrency());
}

std::string last_line(const fs::path& path) {
    std::ifstream in(path);
    std::string line, last;
    while (std::getline(in, line))
        if (!line.empty()) last = line;
    return last;
}

// tools/sweep_report.py: $CYLPACK_TOOLS_DIR, the source tree this binary was built from, or
// ../tools and ../share/cylpack/tools beside the binary.
std::optional<fs::path> report_script(const fs::path& executable) {
    std::vector<fs::path> folders;
    if (const char* env = std::getenv("CYLPACK_TOOLS_DIR")) folders.emplace_back(env);
#ifdef CYLPACK_TOOLS_DIR
    folders.emplace_back(CYLPACK_TOOLS_DIR);
#endif
    folders.push_back(executable.parent_path().parent_path() / "tools");
    folders.push_back(executable.parent_path().parent_path() / "share" / "cylpack" / "tools");
    for (const auto& folder : folders)
        if (fs::exists(folder / "sweep_report.py")) return folder / "sweep_report.py";
    return std::nullopt;
}

// $CYLPACK_PYTHON, else Debian's /usr/bin/python3 (where python3-matplotlib installs; a pyenv or
// venv python3 first on PATH usually lacks it), else python3 from PATH.
std::string python_interpreter() {
    if (const char* env = std::getenv("CYLPACK_PYTHON")) return env;
    if (fs::exists("/usr/bin/python3")) return "/usr/bin/python3";
    return "python3";
}

// Starts `arguments` with stdout and stderr appended to log_path, in a process group of its own
// (so that an interrupt reaches it through this process, which stops it cleanly), and with
// OMP_NUM_THREADS = threads in its environment: a case's pour and analysis take --threads
// themselves, and the variable also holds anything they start (OpenMP's default would otherwise
// take every core beside the other jobs).
pid_t spawn(const std::vector<std::string>& arguments, const fs::path& log_path, int threads) {
    {
        std::ofstream log(log_path, std::ios::app);
        log << "$";
        for (const auto& a : arguments) log << ' ' << a;
        log << '\n';
    }
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(),
                                     O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    posix_spawn_file_actions_addclose(&actions, STDIN_FILENO);
    posix_spawnattr_t attributes;
    posix_spawnattr_init(&attributes);
    posix_spawnattr_setpgroup(&attributes, 0);
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
    std::vector<char*> argv;
    for (const auto& a : arguments) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    std::vector<std::string> environment{"OMP_NUM_THREADS=" + std::to_string(threads)};
    for (char** e = environ; *e != nullptr; ++e)
        if (std::string_view(*e).substr(0, 16) != "OMP_NUM_THREADS=") environment.emplace_back(*e);
    std::vector<char*> envp;
    for (auto& e : environment) envp.push_back(e.data());
    envp.push_back(nullptr);
    pid_t pid = -1;
    const int error = posix_spawn(&pid, argv[0], &actions, &attributes, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attributes);
    return error == 0 ? pid : -1;
}

struct CaseRun {
    const sweep::SweepCase* plan = nullptr;
    fs::path directory;
    sweep::CaseInspection inspection;
    CaseState initial = CaseState::fresh;
    bool running = false;
    bool finished = false;  // done or failed in this session
    double wall_seconds = 0.0;
    std::string failure;
};

class Sweep {
  public:
    Sweep(sweep::SweepPlan plan, fs::path directory, fs::path executable)
        : plan_(std::move(plan)),
          directory_(std::move(directory)),
          executable_(std::move(executable)) {}
    Sweep(const Sweep&) = delete;  // cases_ point into plan_
    Sweep& operator=(const Sweep&) = delete;

    void set_split(sweep::ParallelSplit split) { split_ = split; }
    // Without figures (--no-report) the cases' pours skip their own report too (its POV-Ray
    // pictures are ~20 s of a 10,000-particle case).
    void set_case_reports(bool on) { case_reports_ = on; }

    std::vector<CaseRun>& cases() { return cases_; }
    const sweep::SweepPlan& plan() const { return plan_; }

    void inspect() {
        cases_.clear();
        for (const auto& c : plan_.cases) {
            CaseRun run;
            run.plan = &c;
            run.directory = directory_ / c.name;
            run.inspection = sweep::inspect_case(run.directory, c.config);
            run.initial = run.inspection.state;
            cases_.push_back(std::move(run));
        }
    }

    // Replicas beyond the plan found in the directory (an earlier sweep's with more replicas at
    // some L/D): each done one whose config is the one the plan would give it joins the tables
    // and the manifest, so that those L/D get their spread; the sweep never runs them. Returns a
    // line for each one left out and why.
    std::vector<std::string> adopt_extra_replicas(const sweep::SweepSettings& settings) {
        std::vector<std::string> left_out;
        for (double aspect_ratio : ratios())
            for (int replica :
                 sweep::replicas_beyond_plan(directory_, aspect_ratio, plan_.replicas)) {
                sweep::SweepCase planned = sweep::plan_replica(settings, aspect_ratio, replica);
                CaseRun run;
                run.directory = directory_ / planned.name;
                run.inspection = sweep::inspect_case(run.directory, planned.config);
                run.initial = run.inspection.state;
                if (!run.inspection.config_differences.empty()) {
                    std::string text = planned.name + ": another config (";
                    for (std::size_t k = 0; k < run.inspection.config_differences.size(); ++k)
                        text += (k ? "; " : "") + run.inspection.config_differences[k];
                    left_out.push_back(text + ")");
                } else if (run.inspection.state != CaseState::done) {
                    left_out.push_back(
                        planned.name + ": " + sweep::case_state_name(run.inspection.state) +
                        ", not done (run it with --replicas " + std::to_string(replica + 1) + ")");
                } else {
                    extra_plans_.push_back(std::move(planned));
                    run.plan = &extra_plans_.back();
                    extras_.push_back(std::move(run));
                }
            }
        return left_out;
    }
    const std::vector<CaseRun>& extras() const { return extras_; }

    // Planned cases and adopted extra replicas, by L/D as planned, then replica.
    std::vector<const CaseRun*> all_cases() const {
        std::vector<const CaseRun*> all;
        for (const auto& r : cases_) all.push_back(&r);
        for (const auto& r : extras_) all.push_back(&r);
        const auto ratio_list = ratios();
        const auto position = [&](const CaseRun* r) {
            return std::find(ratio_list.begin(), ratio_list.end(), r->plan->aspect_ratio) -
                   ratio_list.begin();
        };
        std::stable_sort(all.begin(), all.end(), [&](const CaseRun* a, const CaseRun* b) {
            return std::pair(position(a), a->plan->replica) <
                   std::pair(position(b), b->plan->replica);
        });
        return all;
    }

    int count(CaseState state) const {
        return static_cast<int>(std::count_if(cases_.begin(), cases_.end(), [&](const CaseRun& r) {
            return r.inspection.state == state && !r.running;
        }));
    }
    int running() const {
        return static_cast<int>(std::count_if(cases_.begin(), cases_.end(),
                                              [](const CaseRun& r) { return r.running; }));
    }
    int left() const {
        return static_cast<int>(cases_.size()) - count(CaseState::done) - count(CaseState::failed) -
               running();
    }

    void write_manifest() const {
        nlohmann::ordered_json j;
        j["base"] =
            plan_.base ? nlohmann::ordered_json(plan_.base->string()) : nlohmann::ordered_json();
        j["base_seed"] = plan_.base_seed;
        j["replicas"] = plan_.replicas;
        j["aspect_ratios"] = ratios();
        j["jobs"] = split_.jobs;
        j["threads_per_case"] = split_.threads;
        auto list = nlohmann::ordered_json::array();
        for (const CaseRun* run : all_cases()) {
            const CaseRun& r = *run;
            nlohmann::ordered_json c;
            c["name"] = r.plan->name;
            c["aspect_ratio"] = r.plan->aspect_ratio;
            c["replica"] = r.plan->replica;
            c["planned"] = r.plan->replica < plan_.replicas;
            c["seed"] = r.plan->seed;
            c["particle_count"] = r.plan->config.particles.count;
            c["time_step_s"] = r.plan->time_step;
            c["state"] = r.running ? "running" : sweep::case_state_name(r.inspection.state);
            c["settle_reason"] = r.inspection.settle_reason;
            if (r.wall_seconds > 0) c["sweep_wall_time_s"] = r.wall_seconds;
            if (!r.failure.empty()) c["failure"] = r.failure;
            list.push_back(c);
        }
        j["cases"] = list;
        io::write_file_atomic(directory_ / "sweep.json", j.dump(2) + "\n");
    }

    // Runs every case that is not done or failed; false when interrupted.
    bool run() {
        std::vector<std::size_t> queue;
        for (std::size_t k = 0; k < cases_.size(); ++k)
            if (cases_[k].inspection.state != CaseState::done &&
                cases_[k].inspection.state != CaseState::failed)
                queue.push_back(k);
        // Longest first (work ~ N / dt) so that a long case does not start last.
        std::stable_sort(queue.begin(), queue.end(), [&](std::size_t a, std::size_t b) {
            return cases_[a].plan->cost > cases_[b].plan->cost;
        });
        std::reverse(queue.begin(), queue.end());  // popped from the back

        struct Child {
            std::size_t index;
            bool analyzing;
            Clock::time_point started;
        };
        std::map<pid_t, Child> children;
        std::map<std::size_t, Clock::time_point> case_start;
        auto last_report = Clock::now();

        const auto start_step = [&](std::size_t k) -> bool {
            CaseRun& r = cases_[k];
            fs::create_directories(r.directory);
            std::vector<std::string> args{executable_.string()};
            const CaseState state = r.inspection.state;
            const Config& config = r.plan->config;
            if (state == CaseState::analyze) {
                args.insert(args.end(), {"analyze", r.directory.string(), "--threads",
                                         std::to_string(split_.threads)});
            } else if (state == CaseState::resume) {
                args.insert(
                    args.end(),
                    {"pour", "--resume", r.directory.string(), "--threads",
                     std::to_string(split_.threads), "--set",
                     "run.max_time=" + io_number(config.run.max_time), "--set",
                     "run.max_steps=" + std::to_string(config.run.max_steps), "--set",
                     "run.checkpoint_interval=" + io_number(config.run.checkpoint_interval)});
                if (!case_reports_) args.push_back("--no-report");
            } else {
                args.push_back("pour");
                if (plan_.base) args.push_back(fs::absolute(*plan_.base).string());
                for (const auto& o : r.plan->overrides) args.insert(args.end(), {"--set", o});
                // A fresh case holds nothing to keep (inspect_case), but it may hold what a pour
                // killed before its first checkpoint left, or a summary.json that does not
                // parse: --force clears cylpack's files of it, which pour refuses to overwrite.
                args.insert(args.end(), {"--threads", std::to_string(split_.threads), "--force",
                                         "--out", r.directory.string()});
                if (!case_reports_) args.push_back("--no-report");
            }
            const pid_t pid = spawn(args, r.directory / "sweep_child.log", split_.threads);
            if (pid < 0) {
                finish_failed(r, "cannot start " + executable_.string());
                return false;
            }
            children[pid] = Child{k, state == CaseState::analyze, Clock::now()};
            r.running = true;
            return true;
        };

        while (!queue.empty() || !children.empty()) {
            while (!interrupted && static_cast<int>(children.size()) < split_.jobs &&
                   !queue.empty()) {
                const std::size_t k = queue.back();
                queue.pop_back();
                case_start[k] = Clock::now();
                const CaseState state = cases_[k].inspection.state;
                if (start_step(k))
                    event(cases_[k], std::string(state == CaseState::resume    ? "resuming"
                                                 : state == CaseState::analyze ? "analysing"
                                                                               : "started"));
                write_manifest();
            }
            if (interrupted) {
                for (const auto& [pid, child] : children) kill(pid, SIGTERM);
                for (const auto& [pid, child] : children) {
                    int status = 0;
                    waitpid(pid, &status, 0);
                    cases_[child.index].running = false;
                    cases_[child.index].inspection = sweep::inspect_case(
                        cases_[child.index].directory, cases_[child.index].plan->config);
                }
                write_manifest();
                return false;
            }
            int status = 0;
            const pid_t pid = waitpid(-1, &status, WNOHANG);
            if (pid <= 0) {
                std::this_thread::sleep_for(std::chrono::milliseconds(100));
                if (Clock::now() - last_report > std::chrono::seconds(60)) {
                    last_report = Clock::now();
                    std::cout << "sweep: " << counts() << "; ETA " << duration_text(eta())
                              << std::endl;
                }
                continue;
            }
            const auto found = children.find(pid);
            if (found == children.end()) continue;
            const Child child = found->second;
            children.erase(found);
            CaseRun& r = cases_[child.index];
            r.running = false;
            const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
            r.inspection = sweep::inspect_case(r.directory, r.plan->config);
            if (!ok || r.inspection.state == CaseState::failed ||
                (child.analyzing && r.inspection.state != CaseState::done) ||
                (!child.analyzing && r.inspection.state != CaseState::analyze &&
                 r.inspection.state != CaseState::done)) {
                std::string why = WIFEXITED(status)
                                      ? "exit status " + std::to_string(WEXITSTATUS(status))
                                      : "killed by signal " + std::to_string(WTERMSIG(status));
                if (ok)
                    why = std::string("ended without ") +
                          (child.analyzing ? "a complete analysis.json" : "summary.json");
                const std::string last = last_line(r.directory / "sweep_child.log");
                finish_failed(r, std::string(child.analyzing ? "analyze" : "pour") + ": " + why +
                                     (last.empty() ? "" : ": " + last));
                r.wall_seconds =
                    std::chrono::duration<double>(Clock::now() - case_start[child.index]).count();
                write_manifest();
                continue;
            }
            if (r.inspection.state == CaseState::analyze) {
                start_step(child.index);
                write_manifest();
                continue;
            }
            r.finished = true;
            r.wall_seconds =
                std::chrono::duration<double>(Clock::now() - case_start[child.index]).count();
            const std::string reason = r.inspection.settle_reason == "settled"
                                           ? "settled"
                                           : r.inspection.settle_reason + ": not settled";
            event(r, "done in " + duration_text(r.wall_seconds) + " (" + reason + ")");
            write_manifest();
        }
        return true;
    }

    std::string counts() const {
        return format("[%d done | %d running | %d left | %d failed]", count(CaseState::done),
                      running(), left(), count(CaseState::failed));
    }

  private:
    static std::string io_number(double value) {
        std::ostringstream s;
        s.precision(17);
        s << value;
        std::string text = s.str();
        if (text.find_first_of(".e") == std::string::npos) text += ".0";
        return text;
    }

    void finish_failed(CaseRun& r, const std::string& why) {
        r.running = false;
        r.finished = true;
        r.inspection.state = CaseState::failed;
        r.failure = why;
        event(r, "FAILED: " + why + " (see " + (r.directory / "sweep_child.log").string() + ")");
    }

    void event(const CaseRun& r, const std::string& what) {
        std::cout << "sweep: " << counts() << " " << r.plan->name << " " << what << "; ETA "
                  << duration_text(eta()) << std::endl;
    }

    // From the cases this invocation finished, or before any has, the wall times the done
    // cases' summary.json recorded (sweep::estimate_seconds_left).
    double eta() const {
        std::vector<sweep::EtaCase> list;
        for (const auto& r : cases_) {
            sweep::EtaCase c;
            c.cost = r.plan->cost;
            c.left =
                r.inspection.state != CaseState::done && r.inspection.state != CaseState::failed;
            c.finished_here = r.finished && r.inspection.state == CaseState::done;
            c.fresh_here = r.initial == CaseState::fresh;
            c.wall_seconds = r.wall_seconds;
            c.core_seconds = r.inspection.core_seconds;
            list.push_back(c);
        }
        return sweep::estimate_seconds_left(list, split_.jobs, split_.threads);
    }

    std::vector<double> ratios() const {
        std::vector<double> list;
        for (const auto& c : plan_.cases)
            if (std::find(list.begin(), list.end(), c.aspect_ratio) == list.end())
                list.push_back(c.aspect_ratio);
        return list;
    }

    sweep::SweepPlan plan_;
    fs::path directory_;
    sweep::ParallelSplit split_;
    fs::path executable_;
    std::vector<CaseRun> cases_;
    bool case_reports_ = true;
    std::deque<sweep::SweepCase> extra_plans_;  // a deque: extras_ point into it
    std::vector<CaseRun> extras_;
};

int run_sweep(const SweepOptions& options) {
    // The settings: defaults <- sweep file <- command line.
    sweep::SweepSettings settings;
    sweep::SweepFile file;
    std::optional<int> jobs, threads;
    std::string out;
    bool report = true;
    try {
        if (!options.sweep_file.empty()) file = sweep::load_sweep_file(options.sweep_file);
        if (file.base) {
            settings.base = file.base->value;
            settings.base_origin = file.base->origin;
        }
        if (file.aspect_ratios) {
            settings.aspect_ratios = file.aspect_ratios->value;
            settings.aspect_ratios_origin = file.aspect_ratios->origin + " (sweep.aspect_ratios)";
        }
        if (file.replicas) settings.replicas = static_cast<int>(file.replicas->value);
        if (file.seed) settings.base_seed = file.seed->value;
        if (file.jobs) jobs = static_cast<int>(file.jobs->value);
        if (file.threads) threads = static_cast<int>(file.threads->value);
        if (file.out) out = file.out->value;
        if (file.report) report = file.report->value;
        settings.overrides = file.overrides;

        if (!options.aspect_ratios.empty()) {
            settings.aspect_ratios =
                sweep::parse_aspect_ratio_list(options.aspect_ratios, "--aspect-ratios");
            settings.aspect_ratios_origin = "--aspect-ratios";
        }
        if (options.replicas) settings.replicas = *options.replicas;
        if (options.seed) settings.base_seed = *options.seed;
        if (options.jobs) jobs = *options.jobs;
        if (options.threads) threads = *options.threads;
        if (!options.out.empty()) out = options.out;
        if (options.no_report) report = false;
        for (const auto& o : options.overrides) settings.overrides.push_back({o, "--set " + o});
        if (settings.base && !fs::exists(*settings.base))
            throw sweep::SweepError({settings.base_origin + ": base case file " +
                                     settings.base->string() + " does not exist"});
    } catch (const sweep::SweepError& error) {
        std::cerr << "cylpack sweep: " << error.what() << '\n';
        return exit_input_error;
    }
    if ((jobs && *jobs < 1) || (threads && *threads < 1)) {
        std::cerr << "cylpack sweep: --jobs and --threads must be at least 1\n";
        return exit_input_error;
    }

    sweep::SweepPlan plan;
    try {
        plan = sweep::plan_sweep(settings);
    } catch (const sweep::SweepError& error) {
        std::cerr << "cylpack sweep: " << error.what() << '\n';
        return exit_input_error;
    }
    if (out.empty())
        out = options.sweep_file.empty()
                  ? "runs/sweep"
                  : (fs::path("runs") / fs::path(options.sweep_file).stem()).string();
    const fs::path directory(out);
    const fs::path executable = fs::read_symlink("/proc/self/exe");

    Sweep runner(std::move(plan), directory, executable);
    runner.set_case_reports(report);
    runner.inspect();
    std::vector<std::string> mismatches;
    for (const auto& r : runner.cases())
        if (!r.inspection.config_differences.empty()) {
            std::string text = r.directory.string() + " holds a run of another config:";
            for (const auto& d : r.inspection.config_differences) text += "\n    " + d;
            mismatches.push_back(text);
        }
    if (!mismatches.empty()) {
        std::cerr << "cylpack sweep: cannot resume in " << directory << ":\n";
        for (const auto& m : mismatches) std::cerr << "  " << m << '\n';
        std::cerr << "  (use another --out, or delete those case directories)\n";
        return exit_input_error;
    }
    int to_run = 0;
    for (const auto& r : runner.cases())
        if (r.inspection.state != CaseState::done && r.inspection.state != CaseState::failed)
            ++to_run;
    const int cores = usable_cores();
    const sweep::ParallelSplit split = sweep::split_cores(cores, to_run, jobs, threads);
    runner.set_split(split);

    const auto& p = runner.plan();
    std::size_t ratio_count = p.cases.size() / static_cast<std::size_t>(p.replicas);
    std::cout << format(
                     "sweep: %zu cases (%zu L/D x %d replica%s, base seed %lld) in %s: %d "
                     "done, %d to run, %d failed before; %d job%s x %d thread%s on %d cores%s",
                     p.cases.size(), ratio_count, p.replicas, p.replicas == 1 ? "" : "s",
                     static_cast<long long>(p.base_seed), directory.string().c_str(),
                     runner.count(CaseState::done), to_run, runner.count(CaseState::failed),
                     split.jobs, split.jobs == 1 ? "" : "s", split.threads,
                     split.threads == 1 ? "" : "s", cores,
                     split.oversubscribed ? " (oversubscribed: jobs x threads > cores)" : "")
              << std::endl;
    std::vector<std::string> extras_left_out;
    try {
        extras_left_out = runner.adopt_extra_replicas(settings);
    } catch (const sweep::SweepError& error) {
        std::cerr << "cylpack sweep: " << error.what() << '\n';
        return exit_input_error;
    }
    if (!runner.extras().empty()) {
        std::string names;
        for (const auto& r : runner.extras()) names += (names.empty() ? "" : ", ") + r.plan->name;
        std::cout << format("sweep: %zu more replica%s found done in %s, counted in the tables: ",
                            runner.extras().size(), runner.extras().size() == 1 ? "" : "s",
                            directory.string().c_str())
                  << names << std::endl;
    }
    for (const auto& line : extras_left_out)
        std::cout << "sweep: not counted: " << line << std::endl;
    if (options.dry_run) {
        std::cout << "case,aspect_ratio,replica,seed,state,time_step_s,relative_cost\n";
        double max_cost = 0.0;
        for (const auto& r : runner.cases()) max_cost = std::max(max_cost, r.plan->cost);
        for (const auto& r : runner.cases())
            std::cout << format("%s,%s,%d,%lld,%s,%.4g,%.3f\n", r.plan->name.c_str(),
                                sweep::format_aspect_ratio(r.plan->aspect_ratio).c_str(),
                                r.plan->replica, static_cast<long long>(r.plan->seed),
                                sweep::case_state_name(r.inspection.state), r.plan->time_step,
                                r.plan->cost / max_cost);
        return 0;
    }

    std::error_code error;
    fs::create_directories(directory, error);
    if (error) {
        std::cerr << "cylpack sweep: cannot create " << directory << ": " << error.message()
                  << '\n';
        return 1;
    }
    std::optional<io::DirectoryLock> lock;
    try {
        lock = io::DirectoryLock::try_acquire(directory, io::sweep_lock_file_name);
    } catch (const std::runtime_error& e) {
        std::cerr << "cylpack sweep: " << e.what() << '\n';
        return 1;
    }
    if (!lock) {
        std::cerr << "cylpack sweep: another sweep is running in " << directory.string()
                  << " (it holds " << (directory / io::sweep_lock_file_name).string() << ")\n";
        return exit_input_error;
    }

    struct sigaction action {};
    action.sa_handler = on_interrupt;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);

    const auto start = Clock::now();
    runner.write_manifest();
    const bool completed = runner.run();
    if (!completed) {
        std::cout << "sweep: interrupted " << runner.counts()
                  << "; run the same command again to resume" << std::endl;
        return exit_run_failed;
    }

    // Aggregation over the done cases; the failed ones are listed with their failure.
    std::vector<sweep::CaseScalars> scalars;
    bool any_done = false;
    for (const CaseRun* r : runner.all_cases()) {
        if (r->inspection.state == CaseState::done) {
            scalars.push_back(sweep::read_case_scalars(r->directory, r->plan->aspect_ratio,
                                                       r->plan->replica, r->plan->seed));
            any_done = true;
        } else if (r->inspection.state == CaseState::failed) {
            scalars.push_back(sweep::failed_case_scalars(
                r->directory, r->plan->aspect_ratio, r->plan->replica, r->plan->seed,
                r->failure.empty() ? r->inspection.detail : r->failure));
        }
    }
    try {
        io::write_file_atomic(directory / "sweep.csv", sweep::sweep_csv(scalars));
        io::write_file_atomic(directory / "sweep_cases.csv", sweep::sweep_cases_csv(scalars));
        runner.write_manifest();
    } catch (const std::exception& e) {
        std::cerr << "cylpack sweep: " << e.what() << '\n';
        return 1;
    }
    std::cout << "sweep: " << runner.counts() << " in "
              << duration_text(std::chrono::duration<double>(Clock::now() - start).count())
              << "; wrote " << (directory / "sweep.csv").string() << " and "
              << (directory / "sweep_cases.csv").string() << std::endl;

    if (report && any_done) {
        const auto script = report_script(executable);
        if (!script) {
            std::cout << "sweep: report skipped: tools/sweep_report.py not found (set "
                         "CYLPACK_TOOLS_DIR)"
                      << std::endl;
        } else {
            const std::string command =
                python_interpreter() + " '" + script->string() + "' '" + directory.string() + "'";
            const int status = std::system(command.c_str());
            if (!(WIFEXITED(status) && WEXITSTATUS(status) == 0))
                std::cout << "sweep: report failed (" << command
                          << "); the tables are complete; rerun it by hand" << std::endl;
            else
                std::cout << "sweep: report in " << (directory / "report" / "index.html").string()
                          << std::endl;
        }
    }
    return runner.count(CaseState::failed) > 0 ? exit_run_failed : 0;
}

}  // namespace

void add_sweep_command(CLI::App& app, int& exit_code) {
    auto options = std::make_shared<SweepOptions>();
    auto* command = app.add_subcommand(
        "sweep",
        "Pour and analyse one packing per aspect ratio (and replica) in parallel; "
        "sweep.csv and the paper's figures (Figs. 4-14) in DIR/report/");
    command->add_option("sweep_file", options->sweep_file,
                        "Sweep TOML file ([sweep] base, aspect_ratios, replicas, ...; [set])");
    command
        ->add_option("--aspect-ratios", options->aspect_ratios,
                     "Comma-separated L/D values (default: the paper's 22, 0.15 to 5.5)")
        ->type_name("LIST");
    command
        ->add_option("--replicas", options->replicas,
                     "Independent packings per L/D (seeds derived from the base seed)")
        ->check(CLI::PositiveNumber);
    command->add_option("--jobs", options->jobs, "Cases at once (default: cores / threads)")
        ->check(CLI::PositiveNumber);
    command->add_option("--threads", options->threads, "Threads per case (default: cores / jobs)")
        ->check(CLI::PositiveNumber);
    command->add_option("--seed", options->seed,
                        "Base seed (default: run.seed of the base config)");
    command
        ->add_option("-o,--out", options->out,
                     "Sweep directory (default runs/<sweep file stem>, or runs/sweep)")
        ->type_name("DIR");
    add_set_option(*command, options->overrides);
    command->add_flag("--no-report", options->no_report,
                      "Draw no figures: neither DIR/report/ nor each case's own report");
    command->add_flag("--dry-run", options->dry_run,
                      "Print the cases, their seeds and state, and the job split; run nothing");
    command->footer(help_footer);
    command->callback([options, &exit_code] { exit_code = run_sweep(*options); });
}

}  // namespace cylpack::cli
