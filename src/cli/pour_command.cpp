// `cylpack pour`: pours N cylinders into the container until they settle; writes a run dir.
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "cli/commands.hpp"
#include "engine/settle_estimate.hpp"
#include "engine/simulation.hpp"
#include "io/checkpoint.hpp"
#include "io/config.hpp"
#include "io/directory_lock.hpp"
#include "io/run_output.hpp"
#include "io/simulation_config.hpp"
#include "io/source_revision.hpp"
#include "io/vtk_writer.hpp"

namespace cylpack::cli {
namespace {

struct PourOptions {
    std::string case_file;
    std::vector<std::string> overrides;
    std::string out;
    std::optional<std::int64_t> threads;
    std::optional<std::int64_t> seed;
    std::string resume;  // run directory to continue from its checkpoint.bin
    bool no_report = false;
    bool no_analysis = false;
    bool force = false;  // replace the run in --out: remove the files cylpack wrote there first
};

// Bytes a pour of `count` particles needs at the least, estimated before anything is allocated
// so that a run too large for the machine is refused with the numbers instead of ending in a
// bare std::bad_alloc. A lower estimate on purpose (a run it refuses cannot fit; one it lets
// through may still run short): per particle 1 KiB, which is the structure-of-arrays state
// (about 40 doubles: position, velocity, angular momentum and velocity, quaternion, axis,
// force, torque, inertia, radius, length), the cell grid's per-particle arrays (about 10
// words) and the packing.csv row built in memory (16 numbers of up to 24 characters); per
// expected contact two PairContacts (this step's list and the previous one, which carries the
// tangential history) and 400 bytes of the contacts.csv row built in memory, with 3 contacts
// per particle: a mean coordination number of 6, counted once per pair (the regression
// packing of 300 cylinders at L/D = 1 settles at a mean of 5.94, CHANGELOG.md).
constexpr double memory_per_particle = 1024.0;                            // bytes
constexpr double expected_contacts_per_particle = 3.0;                    // pairs, CN / 2
constexpr double memory_per_contact = 2.0 * sizeof(PairContact) + 400.0;  // bytes
double estimated_pour_memory(std::int64_t count) {
    return static_cast<double>(count) *
           (memory_per_particle + expected_contacts_per_particle * memory_per_contact);
}

// MemAvailable of /proc/meminfo in bytes; nothing where it cannot be read (not Linux).
std::optional<double> available_memory() {
    std::ifstream meminfo("/proc/meminfo");
    for (std::string key; meminfo >> key;) {
        double kibibytes = 0.0;
        if (key == "MemAvailable:" && meminfo >> kibibytes) return kibibytes * 1024.0;
        meminfo.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
    }
    return std::nullopt;
}

// Each line of text into the run log.
void log_lines(io::RunLog& log, const std::string& text) {
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);) log.line(line);
}

// The analysis and report at the end of a run (output.analysis, output.report, --no-report,
// --no-analysis). The run's files are written before this. A part that was asked for and
// failed (a file that cannot be written, the report script failing or not found) is returned
// with what failed (both fields empty when none did): the pour then exits 1. A bed too low for the
// analysis's slab, or a missing matplotlib or povray, is a warning in the log only.
struct PostprocessingFailure {
    std::string analysis;  // why the analysis failed, "" when it did not
    std::string report;    // why the report failed, "" when it did not
};
PostprocessingFailure analyse_and_report(const std::filesystem::path& directory,
                                         const Config& config, const PourOptions& options,
                                         io::RunLog& log) {
    PostprocessingFailure failure;
    bool analysed = false;
    const bool report = config.output.report && !options.no_report && !options.no_analysis;
    const bool analysis = (config.output.analysis || report) && !options.no_analysis;
    if (!analysis) return failure;
    try {
        std::ostringstream out, err;
        const AnalysisOutcome outcome = ensure_analysis(directory, true, out, err, "cylpack pour");
        log_lines(log, out.str() + err.str());
        analysed = true;
        if (outcome.status == 3) log.line("warning: no analysis: " + outcome.reason);
        if (outcome.status == 1 || outcome.status == 2) {
            failure.analysis = outcome.reason;
            return failure;  // the report of a failed analysis would fail the same way
        }
        if (!report) return failure;
        log.line("report: into " + (directory / "report").string() + " (--no-report skips it)");
        ReportSettings settings;
        settings.analyse = false;
        if (outcome.status != 0)
            settings.notes.push_back("The analysis could not be made: " + outcome.reason);
        std::ostringstream report_out, report_err;
        const int status = make_report(directory, settings, report_out, report_err);
        log_lines(log, report_out.str() + report_err.str());
        if (status == 0) {
            log.line("report: " + (directory / "report" / "index.html").string());
        } else {
            failure.report = "the report failed (status " + std::to_string(status) +
                             "); run `cylpack report " + directory.string() + "` again";
        }
    } catch (const std::exception& e) {
        (analysed ? failure.report : failure.analysis) =
            std::string(analysed ? "the report failed: " : "the analysis failed: ") + e.what();
    }
    return failure;
}

// The keys --set may change on --resume: they limit or pace the run but do not enter the
// physics, so the continued run still reaches the bits of an uninterrupted one (threads: the
// reduction is thread-count independent).
constexpr std::string_view resumable_keys[] = {"run.max_time", "run.max_steps", "run.threads",
                                               "run.checkpoint_interval"};

bool resumable_override(const std::string& assignment) {
    const std::string key = assignment.substr(0, assignment.find('='));
    for (std::string_view k : resumable_keys)
        if (key == k) return true;
    return false;
}

// "key: a -> b" for every key whose value differs between two configs.
std::string config_differences(const Config& a, const Config& b) {
    std::string out;
    for (const KeyDifference& d : differing_keys(a, b))
        out += "\n  " + std::string(d.key) + ": " + d.value_a + " in the checkpoint, " + d.value_b +
               " in config.toml";
    return out;
}

std::string format(const char* pattern, auto... values) {
    char buffer[640];
    std::snprintf(buffer, sizeof buffer, pattern, values...);
    return buffer;
}

std::string utc_timestamp() {
    const std::time_t now = std::time(nullptr);
    std::tm utc{};
    gmtime_r(&now, &utc);
    char buffer[32];
    std::strftime(buffer, sizeof buffer, "%Y%m%dT%H%M%SZ", &utc);
    return buffer;
}

// The windowed kinetic energy of the last steps, for the estimate of when the run settles.
class SettleHistory {
  public:
    explicit SettleHistory(const SimulationSettings& settings)
        : criterion_{settings.kinetic_energy_threshold, settings.hold_time},
          fit_span_(3.0 * settings.hold_time),
          window_steps_(std::llround(settings.settling_window_fraction * settings.hold_time /
                                     settings.time_step)) {}
    void add(const Simulation& s) {
        // The windowed energy means nothing (0) until the window has filled.
        if (s.step_count() < window_steps_) return;
        samples_.push_back({s.time(), s.windowed_relative_kinetic_energy()});
        // Kept: the fit's span, and a spell below the threshold as long as the hold (a longer
        // one has settled the run).
        while (samples_.front().time < s.time() - fit_span_ - criterion_.hold_time)
            samples_.pop_front();
    }
    SettleEstimate estimate() const {
        const std::vector<EnergySample> samples(samples_.begin(), samples_.end());
        return estimate_settle_time(samples, criterion_, fit_span_);
    }
    // The progress in wall time, at most a point a second, for the rate of the last minute.
    void add_rate(double wall, std::int64_t steps) {
        if (rates_.empty() || wall >= rates_.back().wall + 1.0) rates_.push_back({wall, steps});
        while (rates_.size() > 2 && rates_[1].wall <= wall - rate_span) rates_.pop_front();
    }
    double rate(double wall, std::int64_t steps) const {
        std::vector<RateSample> samples(rates_.begin(), rates_.end());
        samples.push_back({wall, steps});
        return recent_step_rate(samples, rate_span);
    }

  private:
    static constexpr double rate_span = 60.0;  // s of wall time
    SettleCriterion criterion_;
    double fit_span_;
    std::int64_t window_steps_;
    std::deque<EnergySample> samples_;
    std::deque<RateSample> rates_{RateSample{0.0, 0}};
};

// recent_rate: steps per wall second over the last minute, for the times left.
std::string progress_line(const Simulation& s, double wall_seconds, std::int64_t steps_done,
                          const SettleEstimate& settle, double recent_rate) {
    const Progress p = s.progress();
    const double steps_per_second =
        wall_seconds > 0.0 ? static_cast<double>(steps_done) / wall_seconds : 0.0;
    const double step = s.settings().time_step;
    // Wall seconds to simulated time t at the recent rate.
    const auto wall_to = [&](double t) {
        return recent_rate > 0.0 ? std::max(0.0, (t - p.time) / step) / recent_rate : 0.0;
    };
    const double max_time = s.settings().max_time;
    std::string settle_text;
    if (!settle.known)
        settle_text = "settle: no estimate yet (kinetic energy not decaying)";
    else if (settle.settle_time > max_time)
        settle_text = format("settle after max_time (estimate: t = %.3g s)", settle.settle_time);
    else
        settle_text = format("settle in ~%.0f s (estimate: t = %.3g s)",
                             wall_to(settle.settle_time), settle.settle_time);
    // wall: this session's elapsed seconds, so that a log gives simulated against wall time.
    return format(
        "t = %.4f s  step %lld  wall %.1f s  %.0f steps/s  KE/(N m g d_p) = %.3e  "
        "contacts %zu + %zu wall  max overlap %.3e m  %s; max_time in %.0f s (bound)",
        p.time, static_cast<long long>(p.step), wall_seconds, steps_per_second,
        p.relative_kinetic_energy, p.pair_contacts, p.wall_contacts, p.max_overlap,
        settle_text.c_str(), wall_to(max_time));
}

io::ParticleFrameView frame_view(const Simulation& s) {
    io::ParticleFrameView view;
    view.id = s.ids();
    view.position = s.positions();
    view.velocity = s.velocities();
    view.angular_velocity = s.angular_velocities();
    view.orientation = s.orientations();
    view.radius = s.radii();
    view.length = s.lengths();
    return view;
}

// Whether directory/summary.json is the complete summary of a run that ended at `step` (pour
// writes it at the end, after the last checkpoint), and not of a run stopped on an error.
bool summary_is_at_step(const std::filesystem::path& directory, std::int64_t step) {
    std::ifstream in(directory / "summary.json", std::ios::binary);
    if (!in) return false;
    const nlohmann::json summary = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
    if (summary.is_discarded() || !summary.is_object()) return false;
    const auto reason = summary.find("settle_reason");
    const auto steps = summary.find("steps");
    return reason != summary.end() && reason->is_string() && *reason != "error" &&
           steps != summary.end() && steps->is_number_integer() &&
           steps->get<std::int64_t>() == step;
}

// What --resume found in the run directory: the config to continue with and the state.
struct Resumed {
    Config config;
    io::Checkpoint checkpoint;
    std::filesystem::path checkpoint_path;
};

// Loads DIR/config.toml and DIR/checkpoint.bin and checks that they belong together. Prints
// the reason and returns nothing when they cannot be used.
std::optional<Resumed> load_resume(const PourOptions& options,
                                   const std::vector<std::string>& overrides) {
    const std::filesystem::path directory(options.resume);
    const std::filesystem::path config_path = directory / "config.toml";
    Resumed resumed;
    resumed.checkpoint_path = directory / io::checkpoint_file_name;
    if (!options.case_file.empty()) {
        std::cerr << "cylpack pour: --resume takes the config from " << config_path
                  << "; a case file cannot be given with it\n";
        return std::nullopt;
    }
    for (const std::string& assignment : overrides) {
        if (resumable_override(assignment)) continue;
        std::string allowed;
        for (std::string_view k : resumable_keys)
            allowed += (allowed.empty() ? "" : ", ") + std::string(k);
        std::cerr << "cylpack pour: --resume: --set " << assignment
                  << " would change the physics of the run being continued; only " << allowed
                  << " may be set on resume\n";
        return std::nullopt;
    }
    try {
        resumed.checkpoint = io::read_checkpoint(resumed.checkpoint_path);
        const Config on_disk = load_config(config_path);
        const Config in_checkpoint = parse_config(resumed.checkpoint.config_text,
                                                  resumed.checkpoint_path.string() + " (config)");
        if (!(on_disk == in_checkpoint)) {
            std::cerr << "cylpack pour: --resume: " << config_path
                      << " differs from the config stored in " << resumed.checkpoint_path << ":"
                      << config_differences(in_checkpoint, on_disk)
                      << "\n(use --set for the run-limit keys instead of editing config.toml)\n";
            return std::nullopt;
        }
        resumed.config = load_config(config_path, overrides);
    } catch (const io::CheckpointError& error) {
        std::cerr << "cylpack pour: --resume: " << error.what() << "\n";
        return std::nullopt;
    } catch (const ConfigError& error) {
        std::cerr << "cylpack pour: --resume: " << error.what() << "\n";
        return std::nullopt;
    }
    resumed.config.output.directory = directory.string();
    return resumed;
}

int run_pour(const PourOptions& options) {
    std::vector<std::string> overrides = options.overrides;
    if (options.threads) overrides.push_back("run.threads=" + std::to_string(*options.threads));
    if (options.seed) overrides.push_back("run.seed=" + std::to_string(*options.seed));
    Config config;
    std::optional<Resumed> resumed;
    if (!options.resume.empty()) {
        if (!options.out.empty()) {
            std::cerr << "cylpack pour: --resume continues in its own directory; --out cannot be "
                         "given with it\n";
            return exit_input_error;
        }
        resumed = load_resume(options, overrides);
        if (!resumed) return exit_input_error;
        config = resumed->config;
    } else {
        try {
            const std::optional<std::filesystem::path> file =
                options.case_file.empty() ? std::nullopt
                                          : std::optional<std::filesystem::path>(options.case_file);
            config = load_config(file, overrides);
        } catch (const ConfigError& error) {
            std::cerr << "cylpack pour: " << error.what() << "\n";
            return exit_input_error;
        }
    }

    std::filesystem::path directory = resumed                ? std::filesystem::path(options.resume)
                                      : !options.out.empty() ? std::filesystem::path(options.out)
                                      : !config.output.directory.empty()
                                          ? std::filesystem::path(config.output.directory)
                                          : std::filesystem::path("runs") / utc_timestamp();
    std::error_code error;
    std::filesystem::create_directories(directory, error);
    if (error) {
        std::cerr << "cylpack pour: cannot create " << directory << ": " << error.message() << "\n";
        return 1;
    }
    // One run writes a run directory at a time (DESIGN.md): held to the end of this process.
    std::optional<io::DirectoryLock> lock;
    try {
        lock = io::DirectoryLock::try_acquire(directory, io::run_lock_file_name);
    } catch (const std::runtime_error& e) {
        std::cerr << "cylpack pour: " << e.what() << "\n";
        return exit_run_failed;
    }
    if (!lock) {
        std::cerr << "cylpack pour: " << directory.string()
                  << " is in use by another cylpack pour (it holds "
                  << (directory / io::run_lock_file_name).string()
                  << "); wait for that run to end, or give another --out\n";
        return exit_input_error;
    }
    // A run already there is not overwritten without --force (DESIGN.md), which first removes
    // the files cylpack wrote there, so that none of the old run's is left beside the new one.
    std::size_t removed = 0;
    if (!resumed) {
        const io::RunDirectoryState state = io::run_directory_state(directory);
        if (state != io::RunDirectoryState::empty && !options.force) {
            if (state == io::RunDirectoryState::finished)
                std::cerr << "cylpack pour: " << directory.string() << " holds a finished run ("
                          << (directory / "summary.json").string()
                          << "); give --force to replace it (the files cylpack wrote there are "
                             "removed first), or another --out\n";
            else
                std::cerr << "cylpack pour: " << directory.string() << " holds an interrupted run ("
                          << (directory / io::checkpoint_file_name).string()
                          << ", no summary.json); continue it with `cylpack pour --resume "
                          << directory.string()
                          << "`, give --force to replace it, or another --out\n";
            return exit_input_error;
        }
        if (options.force) {
            try {
                removed = io::remove_run_files(directory);
            } catch (const std::runtime_error& e) {
                std::cerr << "cylpack pour: --force: " << e.what() << "\n";
                return exit_run_failed;
            }
        }
    }
    // On resume the directory's own config keeps its output.directory, so that config.toml
    // still matches the checkpoint's copy byte for byte.
    if (!resumed) config.output.directory = directory.string();

    try {
        io::RunLog log(directory / "log.txt");
        const Cylinder shape = particle_shape(config.particles);
        const std::string container = config.container.shape == "box" ? " closed by four side walls"
                                      : config.container.shape == "tube"
                                          ? format(" holding a tube of diameter %.6g m",
                                                   config.container.tube_diameter(config.box))
                                          : " periodic in x and y";
        log.line(
            format("cylpack pour: %lld cylinders, L/D = %.6g (R = %.6g m, L = %.6g m), box "
                   "%.6g x %.6g x %.6g m%s, seed %lld, output %s",
                   static_cast<long long>(config.particles.count), config.particles.aspect_ratio,
                   shape.radius, shape.length, config.box.width_x, config.box.width_y,
                   config.box.height, container.c_str(), static_cast<long long>(config.run.seed),
                   directory.string().c_str()));
        log.line(format("cylpack %s, source revision %s", CYLPACK_VERSION, source_revision()));
        if (options.force)
            log.line(format("--force: removed %zu files of the earlier run in %s", removed,
                            directory.string().c_str()));

        io::RunDescription description;
        description.restitution = restitution_coefficient(config.material.normal_damping);
        description.restitution_unclipped =
            restitution_coefficient_unclipped(config.material.normal_damping);
        description.equivalent_diameter = config.particles.equivalent_diameter;
        log.line(
            format("head-on restitution coefficient of this damping form (mu_n = %.6g): e = "
                   "%.4f (force clipped at 0); the same damping without the clip, as "
                   "LIGGGHTS/EDEM take it: e = %.4f",
                   config.material.normal_damping, description.restitution,
                   description.restitution_unclipped));
        try {
            description.time_step = choose_time_step(config);
        } catch (const SetupError& e) {
            const std::string file =
                resumed ? (directory / "config.toml").string() : options.case_file;
            log.line("cylpack pour: " + config_origin("run.time_step", file, overrides) + ": " +
                     e.what());
            return exit_input_error;
        }
        log.line(std::string("time step: ") + description.time_step.reason);
        if (description.time_step.warning)
            log.line(
                "warning: the time step is above the recommended one; results may be inaccurate");

        const double needed = estimated_pour_memory(config.particles.count);
        if (const std::optional<double> available = available_memory();
            available && needed > *available) {
            log.line(format(
                "cylpack pour: %s: particles.count = %lld needs about %.3g GB of "
                "memory (at least %.0f bytes a particle with its expected contacts), "
                "more than the %.3g GB available (MemAvailable in /proc/meminfo); "
                "lower particles.count",
                config_origin("particles.count",
                              resumed ? (directory / "config.toml").string() : options.case_file,
                              overrides)
                    .c_str(),
                static_cast<long long>(config.particles.count), needed / 1e9,
                estimated_pour_memory(1), *available / 1e9));
            return exit_input_error;
        }

        Simulation simulation(simulation_settings(config, description.time_step));
        description.threads = simulation.thread_count();
        // The analysis and report at the end keep to the same threads (OpenMP's default team).
        omp_set_num_threads(simulation.thread_count());
        if (resumed) {
            try {
                simulation.restore(resumed->checkpoint.state);
            } catch (const std::invalid_argument& e) {
                log.line("cylpack pour: --resume: " + resumed->checkpoint_path.string() + ": " +
                         e.what());
                return exit_input_error;
            }
            // The checkpoint at the end of a finished run: nothing to continue, and its
            // summary.json, which the run's own sessions wrote, stays as it is.
            if (const std::optional<StopReason> stop = simulation.stop_before_step();
                stop && summary_is_at_step(directory, simulation.step_count())) {
                log.line(format(
                    "cylpack pour: --resume: the run in %s is finished at step %lld (t = %.6g s; "
                    "%s); its summary.json and files are left as they are%s",
                    directory.string().c_str(), static_cast<long long>(simulation.step_count()),
                    simulation.time(), stop_reason_name(*stop),
                    *stop == StopReason::settled
                        ? ""
                        : " (--set run.max_time or run.max_steps beyond it to run on)"));
                return 0;
            }
            description.resumed_at_step = simulation.step_count();
            description.earlier_wall_time = resumed->checkpoint.wall_time;
            log.line(format("resumed from %s at step %lld (t = %.6g s)",
                            resumed->checkpoint_path.string().c_str(),
                            static_cast<long long>(simulation.step_count()), simulation.time()));
        }
        io::write_file_atomic(directory / "config.toml", to_toml(config));
        if (!resumed) {
            try {
                simulation.insert_particles(insertion_settings(config));
            } catch (const SetupError& e) {
                // The config asks for more particles than random insertion can place in its
                // box: an input error, as a time step that the config cannot have.
                log.line(std::string("cylpack pour: ") + e.what());
                return exit_input_error;
            }
        }
        log.line(format(
            "%s %zu particles; %d thread%s; until settled (%s), run.max_time = %.6g s "
            "or run.max_steps = %lld",
            resumed ? "restored" : "inserted", simulation.size(), simulation.thread_count(),
            simulation.thread_count() == 1 ? "" : "s", simulation.settling_criterion().c_str(),
            config.run.max_time, static_cast<long long>(config.run.max_steps)));

        // VTK frames every output.frame_interval of simulated time, in whole steps. The config's
        // validation admits only the encodings that parse_vtk_encoding knows.
        const io::VtkEncoding vtk_encoding =
            io::parse_vtk_encoding(config.output.vtk_encoding).value();
        const std::filesystem::path frames = directory / "frames";
        // Each frame is the particles (particles.pvd) and the contact network (contacts.pvd).
        std::optional<io::PvdSeries> series, contact_series;
        std::int64_t frame_every = 0, frame_number = 0;
        const auto frame_name = [](const char* what, std::int64_t number) {
            return format("%s_%06lld.vtp", what, static_cast<long long>(number));
        };
        const auto write_frame = [&](const Simulation& s) {
            const std::string name = frame_name("particles", frame_number);
            const std::string contacts = frame_name("contacts", frame_number++);
            io::write_particles_vtp(frames / name, frame_view(s), s.time(), vtk_encoding);
            io::write_contact_frame(frames / contacts, s, s.time(), vtk_encoding);
            series->add(s.time(), "frames/" + name);
            contact_series->add(s.time(), "frames/" + contacts);
        };
        if (config.output.vtk_frames && config.output.frame_interval > 0.0) {
            std::filesystem::create_directories(frames);
            series.emplace(directory / "particles.pvd");
            contact_series.emplace(directory / "contacts.pvd");
            frame_every = std::max<std::int64_t>(
                1, std::llround(config.output.frame_interval / description.time_step.time_step));
            if (resumed) {
                // The frames the interrupted run wrote (at every frame_every steps) stay listed;
                // numbering continues after them.
                const std::int64_t written = simulation.step_count() / frame_every;
                for (; frame_number <= written; ++frame_number) {
                    const double time = static_cast<double>(frame_number * frame_every) *
                                        description.time_step.time_step;
                    const std::string name = frame_name("particles", frame_number);
                    if (std::filesystem::exists(frames / name)) series->add(time, "frames/" + name);
                    const std::string contacts = frame_name("contacts", frame_number);
                    if (std::filesystem::exists(frames / contacts))
                        contact_series->add(time, "frames/" + contacts);
                }
            } else {
                write_frame(simulation);
            }
        }

        // Checkpoints every run.checkpoint_interval of simulated time, in whole steps, and at
        // the end; the state at an error goes to a file of its own so that checkpoint.bin keeps
        // the last good state to resume from.
        const std::filesystem::path checkpoint_path = directory / io::checkpoint_file_name;
        const std::string config_text = to_toml(config);
        const std::int64_t checkpoint_every =
            config.run.checkpoint_interval > 0.0
                ? std::max<std::int64_t>(1, std::llround(config.run.checkpoint_interval /
                                                         description.time_step.time_step))
                : 0;
        // Progress: a refreshed line on a terminal; otherwise one line per percent of max_time.
        const auto start = std::chrono::steady_clock::now();
        // Each checkpoint carries the run's wall time so far, so that a resumed run's summary
        // counts every session (a version-1 checkpoint's unknown NaN stays NaN).
        const auto write_checkpoint = [&](const Simulation& s, const std::filesystem::path& path) {
            const double session =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            io::write_checkpoint(
                path,
                io::Checkpoint{config_text, description.earlier_wall_time + session, s.state()});
        };
        auto last_refresh = start;
        SettleHistory settle_history(simulation.settings());
        const double percent = 0.01 * config.run.max_time;
        double next_percent = percent * (std::floor(simulation.time() / percent) + 1.0);
        const auto after_step = [&](const Simulation& s) {
            if (frame_every > 0 && s.step_count() % frame_every == 0) write_frame(s);
            if (checkpoint_every > 0 && s.step_count() % checkpoint_every == 0)
                write_checkpoint(s, checkpoint_path);
            const auto now = std::chrono::steady_clock::now();
            const double wall = std::chrono::duration<double>(now - start).count();
            const std::int64_t steps_this_session = s.step_count() - description.resumed_at_step;
            settle_history.add(s);
            settle_history.add_rate(wall, steps_this_session);
            if (log.terminal() && now - last_refresh > std::chrono::milliseconds(500)) {
                last_refresh = now;
                log.transient(progress_line(s, wall, steps_this_session, settle_history.estimate(),
                                            settle_history.rate(wall, steps_this_session)));
            }
            if (s.time() >= next_percent) {
                next_percent += percent;
                const std::string line =
                    progress_line(s, wall, steps_this_session, settle_history.estimate(),
                                  settle_history.rate(wall, steps_this_session));
                if (log.terminal())
                    log.file_only(line);
                else
                    log.line(line);
            }
        };

        RunSummary summary;
        int status = 0;
        try {
            summary = simulation.run(after_step);
        } catch (const SimulationError& e) {
            description.error = e.what();
            summary.total_steps = simulation.step_count();
            summary.simulated_time = simulation.time();
            summary.particle_count = simulation.size();
            summary.max_overlap = simulation.max_overlap();
            summary.kinetic_energy = simulation.kinetic_energy();
            // The contacts of the state at the stop, which contacts.csv lists.
            summary.pair_contacts = simulation.progress().pair_contacts;
            summary.wall_contacts = simulation.progress().wall_contacts;
            log.line(std::string("cylpack pour: run stopped: ") + e.what());
            status = exit_run_failed;
            const std::filesystem::path at_error = directory / "checkpoint_at_error.bin";
            write_checkpoint(simulation, at_error);
            // checkpoint.bin is there only once a periodic checkpoint has been written.
            std::error_code exists_error;
            if (std::filesystem::exists(checkpoint_path, exists_error))
                log.line("state at the stop written to " + at_error.string() + "; " +
                         checkpoint_path.string() + " keeps the last good state");
            else
                log.line(
                    format("state at the stop written to %s; no checkpoint was written "
                           "before it (run.checkpoint_interval = %.6g s), so none holds an "
                           "earlier state",
                           at_error.string().c_str(), config.run.checkpoint_interval));
        }
        if (status == 0 && checkpoint_every > 0) write_checkpoint(simulation, checkpoint_path);
        if (series && status == 0 && simulation.step_count() % frame_every != 0)
            write_frame(simulation);
        // The packing as ParaView draws it best: each cylinder a closed triangle surface.
        if (config.output.surface_mesh)
            io::write_particle_surfaces_vtp(directory / "surfaces.vtp", frame_view(simulation),
                                            io::default_surface_segments, simulation.time(),
                                            vtk_encoding);

        io::write_file_atomic(directory / "packing.csv", io::packing_csv(simulation));
        io::write_file_atomic(directory / "contacts.csv", io::contacts_csv(simulation));
        io::write_file_atomic(directory / "summary.json",
                              io::summary_json(summary, description, simulation));
        if (status == 0) {
            log.line(format(
                "%s at t = %.6g s after %lld steps in %.3f s wall: %.1f steps/s, %.4g "
                "particle-steps/s; max overlap %.3e m (%.3e d_p); crude solid "
                "fraction %.4f",
                stop_reason_name(summary.reason), summary.simulated_time,
                static_cast<long long>(summary.total_steps), summary.wall_time,
                summary.steps_per_second, summary.particle_steps_per_second, summary.max_overlap,
                summary.max_overlap / config.particles.equivalent_diameter,
                io::crude_solid_fraction(simulation)));
            const PostprocessingFailure failed =
                analyse_and_report(directory, config, options, log);
            if (!failed.analysis.empty() || !failed.report.empty()) {
                // summary.json says what failed, beside the run that did not.
                description.analysis_error = failed.analysis;
                description.report_error = failed.report;
                log.line("cylpack pour: the run's files are complete, but " +
                         (failed.analysis.empty() ? failed.report : failed.analysis));
                try {
                    io::write_file_atomic(directory / "summary.json",
                                          io::summary_json(summary, description, simulation));
                } catch (const std::runtime_error& e) {
                    log.line(std::string("cylpack pour: summary.json does not record it: ") +
                             e.what());
                }
                return exit_run_failed;
            }
        }
        return status;
    } catch (const std::bad_alloc&) {
        // The log of the run says why it stopped too; it is opened anew, as the RunLog went
        // with the scope that threw.
        const std::string message =
            "cylpack pour: out of memory (std::bad_alloc) with particles.count = " +
            std::to_string(config.particles.count) +
            ": the run stopped; lower particles.count or free memory";
        std::cerr << message << "\n";
        std::ofstream(directory / "log.txt", std::ios::app) << message << "\n";
        return exit_run_failed;
    } catch (const std::exception& e) {
        // A file of the run that cannot be written (a checkpoint on a full disk, say): the log
        // of the run says so too, as for an out-of-memory stop above.
        const std::string message = std::string("cylpack pour: ") + e.what();
        std::cerr << message << "\n";
        std::ofstream(directory / "log.txt", std::ios::app) << message << "\n";
        return exit_run_failed;
    }
}

}  // namespace

void add_pour_command(CLI::App& app, int& exit_code) {
    auto options = std::make_shared<PourOptions>();
    auto* command = app.add_subcommand(
        "pour",
        "Pour cylinders into the container (the periodic box by default) until they settle; "
        "writes config.toml, "
        "packing.csv, contacts.csv, summary.json, log.txt and VTK frames into the run directory");
    command->add_option("case", options->case_file,
                        "TOML case file (default: the paper's Table 2)");
    add_set_option(*command, options->overrides);
    command->add_option("-o,--out", options->out, "Run directory (default runs/<UTC timestamp>)")
        ->type_name("DIR");
    command->add_option("--threads", options->threads, "Worker threads, 0 = all (run.threads)");
    command->add_option("--seed", options->seed, "Random seed of the insertion (run.seed)");
    auto* force = command->add_flag(
        "--force", options->force,
        "Replace a run already in the --out directory (refused without it): first remove the files "
        "cylpack wrote there (config.toml, packing.csv, contacts.csv, summary.json, log.txt, "
        "checkpoints, VTK files and frames/, the analysis files, report/'s pictures and pages), "
        "and "
        "nothing else");
    command
        ->add_option("--resume", options->resume,
                     "Continue the run in DIR from DIR/checkpoint.bin with DIR/config.toml to the "
                     "same bits as an uninterrupted run; --set may change only run.max_time, "
                     "run.max_steps, run.threads and run.checkpoint_interval")
        ->type_name("DIR")
        ->excludes(force);
    command->add_flag("--no-report", options->no_report,
                      "Do not make the report at the end (output.report); the analysis still "
                      "runs when output.analysis is on");
    command->add_flag("--no-analysis", options->no_analysis,
                      "Neither analyse nor report at the end (output.analysis, output.report)");
    command->callback([options, &exit_code] { exit_code = run_pour(*options); });
}

}  // namespace cylpack::cli
