// End-to-end tests of `cylpack report` and of the report at the end of `cylpack pour`, through
// the built binary on a small pour (60 cylinders, half a second of simulated time).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <regex>
#include <set>
#include <string>

#include "support/command.hpp"

namespace {

namespace fs = std::filesystem;
using ::cylpack::testing::CommandResult;
using ::cylpack::testing::read_text;
using ::cylpack::testing::run_captured;

// A bed of about 6 d_p: high enough for the default slab (2 d_p to H_max - 2 d_p).
const std::string small_pour =
    "pour --set particles.count=60 --set box.width_x=0.035 --set box.width_y=0.035 "
    "--set box.height=0.3 --set run.max_time=0.5 --set output.vtk_frames=false --threads 1 ";

bool shell_succeeds(const std::string& command) {
    const int status = std::system((command + " >/dev/null 2>&1").c_str());
    return status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
}
bool have_povray() {
    return shell_succeeds("command -v povray");
}
bool have_matplotlib() {
    return shell_succeeds("/usr/bin/python3 -c 'import matplotlib'") ||
           shell_succeeds("python3 -c 'import matplotlib'");
}

// Every src= and href= of index.html, as paths relative to the report folder.
std::set<std::string> listed_files(const std::string& html) {
    std::set<std::string> files;
    const std::regex link(R"re((?:src|href)="([^"#:]+)")re");
    for (auto it = std::sregex_iterator(html.begin(), html.end(), link);
         it != std::sregex_iterator(); ++it)
        files.insert((*it)[1].str());
    return files;
}

fs::path scratch(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() /
                         ("cylpack_report_test_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(dir);
    return dir;
}

class ReportCommand : public ::testing::Test {
  protected:
    // One pour for the suite, with the report at its end (on by default).
    static void SetUpTestSuite() {
        run_ = new fs::path(scratch("pour"));
        pour_ = new CommandResult(
            run_captured(CYLPACK_BINARY, small_pour + "--out '" + run_->string() + "'", *run_));
    }
    static void TearDownTestSuite() {
        fs::remove_all(*run_);
        delete run_;
        delete pour_;
    }
    static CommandResult cylpack(const std::string& arguments, const fs::path& capture) {
        return run_captured(CYLPACK_BINARY, arguments, capture);
    }
    static fs::path* run_;
    static CommandResult* pour_;
};
fs::path* ReportCommand::run_ = nullptr;
CommandResult* ReportCommand::pour_ = nullptr;

TEST_F(ReportCommand, PourWritesTheReportAndEveryListedFileIsThere) {
    ASSERT_EQ(pour_->status, 0) << pour_->out << pour_->err;
    const fs::path report = *run_ / "report";
    ASSERT_TRUE(fs::exists(report / "index.html")) << pour_->out << pour_->err;
    EXPECT_TRUE(fs::exists(*run_ / "analysis.json"));
    EXPECT_NE(read_text(*run_ / "log.txt").find("report: "), std::string::npos);

    const std::string html = read_text(report / "index.html");
    const std::set<std::string> files = listed_files(html);
    for (const std::string& name : files) {
        const fs::path path = report / name;
        ASSERT_TRUE(fs::exists(path)) << name << " listed in index.html is missing";
        EXPECT_GT(fs::file_size(path), 0u) << name << " is empty";
    }
    // The data files and the scenes are there whatever is installed.
    for (const char* name :
         {"../analysis.json", "../packing.csv", "../contacts.csv", "../particle_measures.csv",
          "bed_side.pov", "bed_below.pov", "force_network_side.pov"})
        EXPECT_TRUE(files.count(name)) << name << " not listed";
    EXPECT_NE(html.find("packing density"), std::string::npos);

    if (!have_matplotlib()) {
        GTEST_SKIP() << "matplotlib is not installed (apt-get install python3-matplotlib): the "
                        "plot checks are skipped";
    }
    for (const char* plot :
         {"density_profile", "rdf", "rdf_local", "theta_z_hist", "abs_theta_z_hist", "coordination",
          "scenario_fractions", "stack_sizes", "force_pdf_linear", "force_pdf_log", "force_profile",
          "excluded_volume", "porosity_sphericity"}) {
        EXPECT_TRUE(files.count(std::string(plot) + ".png")) << plot;
        EXPECT_TRUE(files.count(std::string(plot) + ".svg")) << plot;
    }
    if (!have_povray()) {
        GTEST_SKIP() << "povray is not installed (apt-get install povray): the picture checks "
                        "are skipped";
    }
    for (const char* picture : {"bed_side.png", "bed_below.png", "force_network_side.png"}) {
        EXPECT_TRUE(files.count(picture)) << picture;
        // A PNG signature, not only some bytes.
        EXPECT_EQ(read_text(report / picture).substr(1, 3), "PNG") << picture;
    }
}

TEST_F(ReportCommand, WithoutPovraySaysWhatToInstallAndStillWritesTheRest) {
    ASSERT_EQ(pour_->status, 0) << pour_->out << pour_->err;
    const fs::path copy = scratch("no_povray");
    fs::create_directories(copy);
    for (const char* name : {"config.toml", "packing.csv", "contacts.csv"})
        fs::copy_file(*run_ / name, copy / name);
    if (!fs::exists("/usr/bin/python3")) {
        fs::remove_all(copy);
        GTEST_SKIP() << "no /usr/bin/python3 to find without a PATH";
    }
    // No PATH: the interpreter is found at /usr/bin/python3, povray not at all.
    const CommandResult bare = run_captured(
        "/usr/bin/env", "PATH=/nonexistent '" CYLPACK_BINARY "' report '" + copy.string() + "'",
        copy.parent_path() / (copy.filename().string() + "_b"));
    EXPECT_EQ(bare.status, 0) << bare.out << bare.err;
    EXPECT_NE(bare.err.find("apt-get install povray"), std::string::npos) << bare.err;
    const std::string html = read_text(copy / "report" / "index.html");
    EXPECT_NE(html.find("apt-get install povray"), std::string::npos);
    const std::set<std::string> files = listed_files(html);
    EXPECT_FALSE(files.count("bed_side.png"));
    EXPECT_TRUE(files.count("bed_side.pov"));
    for (const std::string& name : files) {
        ASSERT_TRUE(fs::exists(copy / "report" / name)) << name;
        EXPECT_GT(fs::file_size(copy / "report" / name), 0u) << name;
    }
    // The analysis ran first, since there was none.
    EXPECT_TRUE(fs::exists(copy / "analysis.json"));
    fs::remove_all(copy);
}

// Without the fixture: ctest runs each test in a process of its own, and these need no pour.
CommandResult cylpack(const std::string& arguments, const fs::path& capture) {
    return run_captured(CYLPACK_BINARY, arguments, capture);
}

TEST(ReportFlags, NoReportFlagKeepsTheAnalysisOnly) {
    const fs::path dir = scratch("no_report");
    const CommandResult run = cylpack(small_pour + "--no-report --out '" + dir.string() + "'",
                                      dir.parent_path() / (dir.filename().string() + "_c"));
    ASSERT_EQ(run.status, 0) << run.err;
    EXPECT_TRUE(fs::exists(dir / "packing.csv"));
    EXPECT_TRUE(fs::exists(dir / "analysis.json"));
    EXPECT_FALSE(fs::exists(dir / "report"));
    fs::remove_all(dir);
}

TEST(ReportFlags, NotARunDirectoryIsAnError) {
    const fs::path dir = scratch("empty");
    fs::create_directories(dir);
    const CommandResult run = cylpack("report '" + dir.string() + "'",
                                      dir.parent_path() / (dir.filename().string() + "_c"));
    EXPECT_EQ(run.status, 2);
    EXPECT_NE(run.err.find("file not found"), std::string::npos) << run.err;
    EXPECT_FALSE(fs::exists(dir / "report"));
    fs::remove_all(dir);
}

}  // namespace
