// End-to-end tests of the physics safety net: a pour, or a sweep's case, killed with SIGKILL past
// a periodic checkpoint and resumed ends in the same bytes as an uninterrupted run, with the same
// or another thread count; and a pour writes the same bytes for 1, 2 and 4 threads.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "io/checkpoint.hpp"
#include "support/command.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using ::cylpack::testing::read_text;

fs::path fresh_directory(const std::string& name) {
    const fs::path directory = fs::temp_directory_path() / ("cylpack_resume_test_" + name);
    fs::remove_all(directory);
    fs::create_directories(directory);
    return directory;
}

// 100 cylinders dropped into a 4 x 4 x 25 cm box for 0.3 s (3467 steps): the bed forms from
// t = 0.1 s on and local damping sets in near the end, so a checkpoint at 0.1 s or 0.2 s carries
// contacts with tangential history and a settling window that the rest of the run goes on
// filling. About 0.6 s on one core.
const std::vector<std::string> small_pour = {
    "--set", "particles.count=100",       "--set", "box.width_x=0.04",
    "--set", "box.width_y=0.04",          "--set", "box.height=0.25",
    "--set", "run.max_time=0.3",          "--set", "run.checkpoint_interval=0.1",
    "--set", "output.frame_interval=0.02"};

// The least number of steps a killed run has gone on past its checkpoint: more than a frame
// interval (231 steps), so that a frame written after the checkpoint is lost and written again.
constexpr std::int64_t steps_lost = 300;

// 200 cylinders in 5 x 5 cm for 0.25 s: about 800 candidate pairs a step on average, more at the
// end, so that the narrow phase's blocks of 256 candidates are shared out between 4 threads.
// About 1.6 s on one core.
const std::vector<std::string> threads_pour = {
    "--set", "particles.count=200",       "--set", "box.width_x=0.05",
    "--set", "box.width_y=0.05",          "--set", "box.height=0.25",
    "--set", "run.max_time=0.25",         "--set", "run.checkpoint_interval=0.1",
    "--set", "output.frame_interval=0.02"};

// `cylpack pour` with sets and more arguments, without the analysis at the end.
std::vector<std::string> pour_arguments(const std::vector<std::string>& sets,
                                        const std::vector<std::string>& more) {
    std::vector<std::string> arguments{"pour", "--no-analysis"};
    arguments.insert(arguments.end(), sets.begin(), sets.end());
    arguments.insert(arguments.end(), more.begin(), more.end());
    return arguments;
}

// Starts `cylpack arguments` with stdout and stderr into output (support/command.hpp).
pid_t start(const std::vector<std::string>& arguments, const fs::path& output) {
    return cylpack::testing::start_in_background(CYLPACK_BINARY, arguments, output);
}

// The raw wait status of a child of this process; -1 when it is not one.
int wait_for(pid_t pid) {
    int status = 0;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) return -1;
    return status;
}

std::string describe(int status) {
    if (status == -1) return "not a child of the test";
    if (WIFEXITED(status)) return "exit status " + std::to_string(WEXITSTATUS(status));
    if (WIFSIGNALED(status)) return "killed by signal " + std::to_string(WTERMSIG(status));
    return "wait status " + std::to_string(status);
}

struct Finished {
    int status = -1;
    std::string output;
};

// Runs `cylpack arguments` to its end.
Finished run(const std::vector<std::string>& arguments, const fs::path& output) {
    Finished f;
    const pid_t pid = start(arguments, output);
    if (pid < 0) return f;
    const int status = wait_for(pid);
    f.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    f.output = read_text(output);
    return f;
}

// The step of the latest progress line ("t = 0.1234 s  step 1234  wall ...") in a run's log.
std::int64_t last_logged_step(const std::string& log) {
    constexpr std::string_view marker = " s  step ";
    std::int64_t step = -1;
    for (std::size_t at = log.find(marker); at != std::string::npos; at = log.find(marker, at + 1))
        step = std::stoll(log.substr(at + marker.size(), 20));
    return step;
}

// The processes whose parent is pid, from /proc/*/stat (the field after the command's ")").
std::vector<pid_t> children_of(pid_t pid) {
    std::vector<pid_t> children;
    for (const auto& entry : fs::directory_iterator("/proc")) {
        const std::string name = entry.path().filename().string();
        if (name.find_first_not_of("0123456789") != std::string::npos) continue;
        const std::string stat = read_text(entry.path() / "stat");
        const std::size_t close = stat.rfind(')');
        if (close == std::string::npos) continue;
        std::istringstream fields(stat.substr(close + 1));
        char state = 0;
        pid_t parent = 0;
        if (fields >> state >> parent && parent == pid) children.push_back(std::stoi(name));
    }
    return children;
}

// Waits until every thread of pid is stopped (or gone), so that the files it leaves are the
// ones seen.
void wait_stopped(pid_t pid) {
    const fs::path tasks = fs::path("/proc") / std::to_string(pid) / "task";
    for (bool stopped = false; !stopped;) {
        stopped = true;
        std::error_code error;
        for (const auto& task : fs::directory_iterator(tasks, error)) {
            const std::string stat = read_text(task.path() / "stat");
            const std::size_t close = stat.rfind(')');
            if (close != std::string::npos && close + 2 < stat.size() &&
                std::string_view("TtZX").find(stat[close + 2]) == std::string_view::npos)
                stopped = false;
        }
        if (!stopped) std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
}

// What the run directory held when its processes were killed.
struct Interruption {
    std::vector<pid_t> killed;            // the process given, then its children
    std::int64_t checkpoint_step = -1;    // of checkpoint.bin
    std::size_t checkpoint_contacts = 0;  // pair contacts (with their histories) in it
    std::int64_t logged_step = -1;        // of log.txt's latest progress line
};

std::string describe_kill(const Interruption& at, std::int64_t total_steps) {
    return "killed at step " + std::to_string(at.logged_step) + " of " +
           std::to_string(total_steps) + ", past the checkpoint at step " +
           std::to_string(at.checkpoint_step) + " (" + std::to_string(at.checkpoint_contacts) +
           " pair contacts)";
}

// Kills pid and its children with SIGKILL once run_directory holds a checkpoint and log.txt
// shows the run at least `beyond` steps past it, before its packing.csv exists. Each look is
// taken with the processes stopped (SIGSTOP; they are let go on if it is too early), so what it
// found is what the kill leaves. An empty list of killed processes: pid ended first (it is left
// to be waited for), or the run wrote packing.csv first, or 120 s passed; what is left of them is
// killed then.
Interruption kill_past_checkpoint(pid_t pid, const fs::path& run_directory, std::int64_t beyond) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    const fs::path checkpoint = run_directory / cylpack::io::checkpoint_file_name;
    const auto kill_all = [](const std::vector<pid_t>& processes) {
        for (const pid_t p : processes) kill(p, SIGKILL);
    };
    while (std::chrono::steady_clock::now() < deadline) {
        siginfo_t ended{};  // left to be waited for (WNOWAIT)
        if (waitid(P_PID, static_cast<id_t>(pid), &ended, WEXITED | WNOHANG | WNOWAIT) != 0 ||
            ended.si_pid == pid)
            return Interruption{};
        if (!fs::exists(checkpoint)) {
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
            continue;
        }
        kill(pid, SIGSTOP);
        wait_stopped(pid);
        std::vector<pid_t> processes{pid};
        for (const pid_t child : children_of(pid)) {
            kill(child, SIGSTOP);
            wait_stopped(child);
            processes.push_back(child);
        }
        if (fs::exists(run_directory / "packing.csv")) {  // too late: the pour has ended
            kill_all(processes);
            return Interruption{};
        }
        Interruption seen;
        seen.logged_step = last_logged_step(read_text(run_directory / "log.txt"));
        try {
            const auto state = cylpack::io::read_checkpoint(checkpoint).state;
            seen.checkpoint_step = state.step_count;
            seen.checkpoint_contacts = state.pair_contacts.size();
        } catch (const std::exception& e) {
            kill_all(processes);
            ADD_FAILURE() << e.what();
            return Interruption{};
        }
        if (seen.logged_step >= seen.checkpoint_step + beyond) {
            kill_all(processes);
            seen.killed = processes;
            return seen;
        }
        for (auto p = processes.rbegin(); p != processes.rend(); ++p) kill(*p, SIGCONT);
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    std::vector<pid_t> processes{pid};
    for (const pid_t child : children_of(pid)) processes.push_back(child);
    kill_all(processes);
    return Interruption{};
}

// Every file under directory by its relative path, but for those named in skip.
std::map<std::string, std::string> files_under(const fs::path& directory,
                                               const std::set<std::string>& skip) {
    std::map<std::string, std::string> files;
    for (const auto& entry : fs::recursive_directory_iterator(directory)) {
        if (!entry.is_regular_file()) continue;
        const std::string name = fs::relative(entry.path(), directory).string();
        if (!skip.contains(name)) files[name] = read_text(entry.path());
    }
    return files;
}

// The first line where a and b differ, for a failure message.
std::string first_difference(const std::string& a, const std::string& b) {
    std::istringstream in_a(a), in_b(b);
    std::string line_a, line_b;
    for (int line = 1;; ++line) {
        const bool more_a = static_cast<bool>(std::getline(in_a, line_a));
        const bool more_b = static_cast<bool>(std::getline(in_b, line_b));
        if (!more_a && !more_b) return "the same lines";
        if (line_a != line_b || more_a != more_b)
            return "line " + std::to_string(line) + ":\n  " + (more_a ? line_a : "(end)") + "\n  " +
                   (more_b ? line_b : "(end)");
    }
}

// The files every run directory must hold and that must be the same bytes in two runs of one
// config: the packing, the contacts, the surfaces, both VTK series and their frames. config.toml
// and checkpoint.bin name the run directory and threads; summary.json and log.txt hold wall
// times.
const std::set<std::string> run_specific = {"config.toml", "checkpoint.bin", "summary.json",
                                            "log.txt"};

// Expects run's result files to be byte for byte those of reference, and asserts that there are
// files to compare: a packing and contact list with rows, and at least `frames` frames.
void expect_same_results(const fs::path& reference, const fs::path& run, std::size_t frames) {
    const auto expected = files_under(reference, run_specific);
    const auto got = files_under(run, run_specific);
    for (const char* file :
         {"packing.csv", "contacts.csv", "surfaces.vtp", "particles.pvd", "contacts.pvd"}) {
        ASSERT_TRUE(expected.contains(file)) << reference / file;
        EXPECT_GT(std::count(expected.at(file).begin(), expected.at(file).end(), '\n'), 10)
            << reference / file;
    }
    std::size_t frame_count = 0;
    for (const auto& [name, text] : expected) frame_count += name.starts_with("frames/") ? 1 : 0;
    EXPECT_GE(frame_count, 2 * frames) << reference;  // particles and contacts per frame
    // One failure naming every file that differs, with the first differing line of the first.
    std::vector<std::string> missing, extra, differing;
    std::string detail;
    for (const auto& [name, text] : expected) {
        const auto found = got.find(name);
        if (found == got.end()) {
            missing.push_back(name);
        } else if (found->second != text) {
            if (differing.empty()) detail = name + ", " + first_difference(text, found->second);
            differing.push_back(name);
        }
    }
    for (const auto& [name, text] : got)
        if (!expected.contains(name)) extra.push_back(name);
    const auto list = [](const std::vector<std::string>& names) {
        std::string text;
        for (const auto& n : names) text += " " + n;
        return text;
    };
    EXPECT_TRUE(missing.empty() && extra.empty() && differing.empty())
        << run << " against " << reference << " (" << expected.size() << " files):\n"
        << "differ:" << list(differing) << "\nmissing:" << list(missing)
        << "\nnot in the reference:" << list(extra) << "\nfirst difference: " << detail;
}

nlohmann::json summary_of(const fs::path& run_directory) {
    return nlohmann::json::parse(read_text(run_directory / "summary.json"));
}

// ---------------------------------------------------------------------------------------------
// A pour killed past a checkpoint and resumed

// Pours small_pour uninterrupted with first_threads, and again killed with SIGKILL at least
// steps_lost steps past a periodic checkpoint and resumed with resume_threads: the same bytes.
void kill_and_resume_pour(const std::string& name, int first_threads, int resume_threads) {
    const fs::path root = fresh_directory(name);
    const std::string threads = std::to_string(first_threads);
    const Finished reference =
        run(pour_arguments(small_pour, {"--threads", threads, "--out", (root / "whole").string()}),
            root / "whole.out");
    ASSERT_EQ(reference.status, 0) << reference.output;
    const std::int64_t total_steps = summary_of(root / "whole")["steps"].get<std::int64_t>();

    const fs::path interrupted = root / "interrupted";
    const pid_t pid =
        start(pour_arguments(small_pour, {"--threads", threads, "--out", interrupted.string()}),
              root / "interrupted.out");
    ASSERT_GT(pid, 0);
    const Interruption at = kill_past_checkpoint(pid, interrupted, steps_lost);
    const int status = wait_for(pid);
    ASSERT_FALSE(at.killed.empty())
        << "the pour ended, or wrote its packing, before it was past a checkpoint ("
        << describe(status) << "); it must run longer\n"
        << read_text(root / "interrupted.out");
    // Killed for real, past a checkpoint of the pour (not its end state), before its end.
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << describe(status);
    std::cout << describe_kill(at, total_steps) << std::endl;
    EXPECT_GT(at.checkpoint_step, 0);
    EXPECT_LT(at.checkpoint_step, total_steps);
    EXPECT_GE(at.logged_step, at.checkpoint_step + steps_lost);
    EXPECT_LT(at.logged_step, total_steps);
    EXPECT_GT(at.checkpoint_contacts, 10u);
    EXPECT_FALSE(fs::exists(interrupted / "packing.csv"));
    EXPECT_FALSE(fs::exists(interrupted / "summary.json"));
    EXPECT_EQ(cylpack::io::read_checkpoint(interrupted / cylpack::io::checkpoint_file_name)
                  .state.step_count,
              at.checkpoint_step);

    const Finished resumed = run({"pour", "--resume", interrupted.string(), "--threads",
                                  std::to_string(resume_threads), "--no-analysis"},
                                 root / "resumed.out");
    ASSERT_EQ(resumed.status, 0) << resumed.output;
    const auto summary = summary_of(interrupted);
    EXPECT_EQ(summary["resumed_at_step"].get<std::int64_t>(), at.checkpoint_step);
    EXPECT_EQ(summary["steps"].get<std::int64_t>(), total_steps);
    EXPECT_EQ(summary["threads"].get<int>(), resume_threads);
    expect_same_results(root / "whole", interrupted, 15);
    fs::remove_all(root);
}

TEST(ResumeAfterKill, PourWithTheSameThreadsEndsInTheUninterruptedBytes) {
    kill_and_resume_pour("pour_same_threads", 1, 1);
}

TEST(ResumeAfterKill, PourWithOtherThreadsEndsInTheUninterruptedBytes) {
    kill_and_resume_pour("pour_other_threads", 1, 2);
}

// ---------------------------------------------------------------------------------------------
// A sweep killed while its case pours, and run again

// Makes this process the parent of the processes its children leave orphaned, for one test, so
// that a sweep's case pour killed with its sweep can be waited for like a child.
class ChildSubreaper {
  public:
    ChildSubreaper() : set_(prctl(PR_SET_CHILD_SUBREAPER, 1) == 0) {}
    ~ChildSubreaper() {
        if (set_) prctl(PR_SET_CHILD_SUBREAPER, 0);
    }
    bool set() const { return set_; }

  private:
    bool set_;
};

// One L/D, one job, one thread: the sweep's pour is its one child.
std::vector<std::string> sweep_arguments(const fs::path& out) {
    std::vector<std::string> arguments{
        "sweep", "--aspect-ratios", "1",     "--jobs",     "1",     "--threads",
        "1",     "--no-report",     "--out", out.string(), "--set", "output.vtk_frames=false"};
    arguments.insert(arguments.end(), small_pour.begin(), small_pour.end());
    return arguments;
}

TEST(ResumeAfterKill, SweepCaseKilledMidPourEndsInTheUninterruptedBytes) {
    const ChildSubreaper subreaper;
    ASSERT_TRUE(subreaper.set()) << "prctl(PR_SET_CHILD_SUBREAPER): " << std::strerror(errno);
    const fs::path root = fresh_directory("sweep");
    const Finished reference = run(sweep_arguments(root / "whole"), root / "whole.out");
    ASSERT_EQ(reference.status, 0) << reference.output;
    const fs::path reference_case = root / "whole" / "ar1.0";
    ASSERT_TRUE(fs::exists(reference_case / "analysis.json")) << reference.output;
    const std::int64_t total_steps = summary_of(reference_case)["steps"].get<std::int64_t>();

    const fs::path out = root / "interrupted";
    const fs::path interrupted_case = out / "ar1.0";
    const pid_t pid = start(sweep_arguments(out), root / "interrupted.out");
    ASSERT_GT(pid, 0);
    const Interruption at = kill_past_checkpoint(pid, interrupted_case, steps_lost);
    const int status = wait_for(pid);
    ASSERT_FALSE(at.killed.empty())
        << "the case's pour ended, or wrote its packing, before it was past a checkpoint (sweep: "
        << describe(status) << "); it must run longer\n"
        << read_text(root / "interrupted.out");
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << describe(status);
    std::cout << describe_kill(at, total_steps) << std::endl;
    // The sweep and its case's pour, both killed (the pour is this process's child now).
    ASSERT_EQ(at.killed.size(), 2u);
    const int pour_status = wait_for(at.killed[1]);
    EXPECT_TRUE(WIFSIGNALED(pour_status) && WTERMSIG(pour_status) == SIGKILL)
        << describe(pour_status);
    EXPECT_GT(at.checkpoint_step, 0);
    EXPECT_LT(at.checkpoint_step, total_steps);
    EXPECT_GE(at.logged_step, at.checkpoint_step + steps_lost);
    EXPECT_LT(at.logged_step, total_steps);
    EXPECT_GT(at.checkpoint_contacts, 10u);
    EXPECT_FALSE(fs::exists(interrupted_case / "packing.csv"));
    EXPECT_FALSE(fs::exists(interrupted_case / "summary.json"));

    const Finished again = run(sweep_arguments(out), root / "again.out");
    ASSERT_EQ(again.status, 0) << again.output;
    EXPECT_NE(again.output.find("ar1.0 resuming"), std::string::npos) << again.output;
    EXPECT_TRUE(fs::exists(interrupted_case / "analysis.json")) << again.output;
    const auto summary = summary_of(interrupted_case);
    EXPECT_EQ(summary["resumed_at_step"].get<std::int64_t>(), at.checkpoint_step);
    EXPECT_EQ(summary["steps"].get<std::int64_t>(), total_steps);
    for (const char* file : {"packing.csv", "contacts.csv"}) {
        const std::string expected = read_text(reference_case / file);
        EXPECT_GT(std::count(expected.begin(), expected.end(), '\n'), 10) << file;
        const std::string got = read_text(interrupted_case / file);
        EXPECT_TRUE(got == expected)
            << interrupted_case / file << " differs from " << reference_case / file << " at "
            << first_difference(expected, got);
    }
    fs::remove_all(root);
}

// ---------------------------------------------------------------------------------------------
// The thread count

TEST(ThreadCount, PourIsTheSameBytesForOneTwoAndFourThreads) {
    const fs::path root = fresh_directory("threads");
    for (const int threads : {1, 2, 4}) {
        const std::string name = "threads" + std::to_string(threads);
        const Finished f = run(pour_arguments(threads_pour, {"--threads", std::to_string(threads),
                                                             "--out", (root / name).string()}),
                               root / (name + ".out"));
        ASSERT_EQ(f.status, 0) << f.output;
        EXPECT_EQ(summary_of(root / name)["threads"].get<int>(), threads);
    }
    expect_same_results(root / "threads1", root / "threads2", 12);
    expect_same_results(root / "threads1", root / "threads4", 12);
    fs::remove_all(root);
}

}  // namespace
