// End-to-end test of `cylpack pour`: a tiny run writes every file of the run directory with the
// contracted headers, and bad input is refused with a clear message.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/command.hpp"
#include "support/vtk_xml_reader.hpp"

namespace {

std::string read_file(const std::filesystem::path& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

std::string first_line(const std::string& text) {
    return text.substr(0, text.find('\n'));
}

std::filesystem::path fresh_directory(const std::string& name) {
    const auto directory = std::filesystem::temp_directory_path() / ("cylpack_pour_test_" + name);
    std::filesystem::remove_all(directory);
    return directory;
}

int run(const std::string& arguments, const std::filesystem::path& log) {
    const std::string command =
        std::string(CYLPACK_BINARY) + " pour " + arguments + " > " + log.string() + " 2>&1";
    return WEXITSTATUS(std::system(command.c_str()));
}

TEST(PourCommand, TinyRunWritesTheRunDirectory) {
    const auto directory = fresh_directory("tiny");
    const auto log = directory.string() + ".out";
    const int status =
        run("--set particles.count=30 --set box.width_x=0.05 --set box.width_y=0.05 "
            "--set box.height=0.1 --set run.max_steps=200 --set output.frame_interval=0.01 "
            "--threads 2 --seed 5 --out " +
                directory.string(),
            log);
    ASSERT_EQ(status, 0) << read_file(log);
    EXPECT_EQ(first_line(read_file(directory / "packing.csv")),
              "id,x,y,z,qw,qx,qy,qz,R,L,vx,vy,vz,wx,wy,wz");
    // DESIGN.md's columns in its order, then the wall's name.
    EXPECT_EQ(first_line(read_file(directory / "contacts.csv")),
              "i,j,partner,scenario,overlap,nx,ny,nz,px,py,pz,fn,ftx,fty,ftz,wall");
    const std::string config = read_file(directory / "config.toml");
    EXPECT_NE(config.find("seed = 5"), std::string::npos);
    EXPECT_NE(config.find("threads = 2"), std::string::npos);
    const auto summary = nlohmann::json::parse(read_file(directory / "summary.json"));
    EXPECT_EQ(summary["steps"], 200);
    EXPECT_EQ(summary["settle_reason"], "step limit");
    EXPECT_GT(summary["time_step"].get<double>(), 0.0);
    EXPECT_NEAR(summary["restitution_coefficient"].get<double>(), 0.4231, 1e-3);
    EXPECT_EQ(summary["particle_count"], 30);
    EXPECT_NE(summary["settle_criterion"].get<std::string>().find("averaged over the last"),
              std::string::npos);
    EXPECT_TRUE(std::filesystem::exists(directory / "checkpoint.bin"));  // written at the end
    // Provenance: the version and the source revision of the binary, as --version states them.
    EXPECT_EQ(summary["cylpack_version"], CYLPACK_VERSION);
    const std::string revision = summary["source_revision"].get<std::string>();
    EXPECT_FALSE(revision.empty());
    const auto version_log = directory.string() + ".version";
    ASSERT_EQ(WEXITSTATUS(std::system(
                  (std::string(CYLPACK_BINARY) + " --version > " + version_log + " 2>&1").c_str())),
              0);
    EXPECT_EQ(first_line(read_file(version_log)),
              "cylpack " CYLPACK_VERSION ", source revision " + revision);
    const std::string run_log = read_file(directory / "log.txt");
    EXPECT_NE(run_log.find("source revision " + revision), std::string::npos) << run_log;
    EXPECT_NE(run_log.find("time step: automatic"), std::string::npos) << run_log;
    EXPECT_NE(run_log.find("restitution"), std::string::npos);
    EXPECT_TRUE(std::filesystem::exists(directory / "particles.pvd"));
    std::size_t rows = 0;
    std::istringstream packing(read_file(directory / "packing.csv"));
    for (std::string line; std::getline(packing, line);) ++rows;
    EXPECT_EQ(rows, 31u);
}

// A box at the config's limit (two bounding diameters: 28.3 mm at L/D = 1) is analysed: the
// gap-tolerant CN is given only for the gaps whose grown cylinders the box holds twice over, here
// d_p/400 and d_p/200 (four grown bounding radii: 28.35 and 28.43 mm <= 28.5 mm), not d_p/100
// or d_p/50 (28.57 and 28.85 mm).
TEST(PourCommand, NarrowBoxIsAnalysedWithTheGapsItHolds) {
    const auto directory = fresh_directory("narrow");
    const auto log = directory.string() + ".out";
    ASSERT_EQ(run("--set particles.count=20 --set box.width_x=0.0285 --set box.width_y=0.0285 "
                  "--set box.height=0.5 --set run.max_steps=300 --no-report --out " +
                      directory.string(),
                  log),
              0)
        << read_file(log);
    const auto analysis = nlohmann::json::parse(read_file(directory / "analysis.json"));
    const auto& within = analysis["coordination"]["mean_within_gap"];
    EXPECT_TRUE(within.contains("dp_over_400")) << within.dump();
    EXPECT_TRUE(within.contains("dp_over_200")) << within.dump();
    EXPECT_FALSE(within.contains("dp_over_100")) << within.dump();
    EXPECT_FALSE(within.contains("dp_over_50")) << within.dump();
    // What the numbers count is said beside them (coordination.hpp: not the surface distance).
    const std::string rule = analysis["coordination"].value("mean_within_gap_rule", "");
    EXPECT_NE(rule.find("R + g/2 and length L + g"), std::string::npos) << rule;
    EXPECT_NE(rule.find("sqrt(2) g"), std::string::npos) << rule;
    std::filesystem::remove_all(directory);
}

// The contact network frames: as many lines as contacts.csv has rows, and every pair line no
// longer than two bounding radii (a pair across the periodic boundary is drawn to the nearest
// image of j, not across the box: the box is 3 cm wide, a contact 1.4 cm at most). The frames and
// surfaces are zlib-compressed binary by default and text with output.vtk_encoding = "ascii", and
// the same run gives the same values either way.
TEST(PourCommand, ContactFramesAndTheSurfaceMeshAreWritten) {
    const std::string arguments =
        "--set particles.count=20 --set box.width_x=0.03 --set box.width_y=0.03 "
        "--set box.height=0.12 --set run.max_time=0.25 --set output.frame_interval=0.25 "
        "--no-report --no-analysis --threads 1 ";
    const auto directory = fresh_directory("frames");
    const auto log = directory.string() + ".out";
    ASSERT_EQ(run(arguments + "--out " + directory.string(), log), 0) << read_file(log);
    const auto text_directory = fresh_directory("frames_ascii");
    ASSERT_EQ(
        run(arguments + "--set output.vtk_encoding=ascii --out " + text_directory.string(), log), 0)
        << read_file(log);
    EXPECT_TRUE(std::filesystem::exists(directory / "surfaces.vtp"));
    const std::string pvd = read_file(directory / "contacts.pvd");
    EXPECT_NE(pvd.find("frames/contacts_000001.vtp"), std::string::npos) << pvd;
    const auto frame =
        cylpack::reference::read_vtk_xml(directory / "frames" / "contacts_000001.vtp");
    const auto& piece = frame.root.child("PolyData").child("Piece");

    std::size_t contacts = 0;
    std::istringstream csv(read_file(directory / "contacts.csv"));
    std::string line;
    std::getline(csv, line);
    while (std::getline(csv, line)) ++contacts;
    ASSERT_GT(contacts, 10u);
    EXPECT_EQ(piece.integer_attribute("NumberOfLines"), static_cast<long long>(contacts));

    const std::vector<double> points =
        cylpack::reference::array_values(frame, piece.child("Points").child("DataArray"));
    ASSERT_EQ(points.size(), 6 * contacts);
    const double bounding_radius = std::sqrt(0.005 * 0.005 + 0.005 * 0.005);  // R = L/2 = 5 mm
    for (std::size_t k = 0; k < contacts; ++k) {
        const double* a = &points[6 * k];
        const double* b = a + 3;
        const double length =
            std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                      (a[2] - b[2]) * (a[2] - b[2]));
        EXPECT_LE(length, 2.0 * bounding_radius) << "contact line " << k;
    }

    for (const char* file :
         {"frames/particles_000001.vtp", "frames/contacts_000001.vtp", "surfaces.vtp"}) {
        const auto binary = cylpack::reference::read_vtk_xml(directory / file);
        const auto text = cylpack::reference::read_vtk_xml(text_directory / file);
        EXPECT_EQ(binary.root.attribute("compressor"), "vtkZLibDataCompressor") << file;
        EXPECT_TRUE(binary.has_appended_data) << file;
        EXPECT_FALSE(text.has_appended_data) << file;
        EXPECT_LT(std::filesystem::file_size(directory / file),
                  std::filesystem::file_size(text_directory / file))
            << file;
        const auto& binary_piece = binary.root.child("PolyData").child("Piece");
        const auto& text_piece = text.root.child("PolyData").child("Piece");
        std::size_t arrays = 0;
        for (const auto& section : binary_piece.children) {
            for (const auto& array : section.children) {
                const std::string& name = array.attribute("Name");
                EXPECT_EQ(array.attribute("format"), "appended") << file << " " << name;
                const auto& text_array = text_piece.child(section.name).array(name);
                EXPECT_EQ(text_array.attribute("format"), "ascii") << file << " " << name;
                const std::vector<double> decoded = cylpack::reference::array_values(binary, array);
                EXPECT_FALSE(decoded.empty()) << file << " " << name;
                EXPECT_EQ(decoded, cylpack::reference::array_values(text, text_array))
                    << file << " " << name;
                ++arrays;
            }
        }
        EXPECT_GE(arrays, 5u) << file;
    }
    std::filesystem::remove_all(directory);
    std::filesystem::remove_all(text_directory);
}

TEST(PourCommand, UnstableTimeStepIsRefused) {
    const auto directory = fresh_directory("unstable");
    const auto log = directory.string() + ".out";
    // A step refused from the config is an input error (DESIGN.md: exit status 2).
    EXPECT_EQ(run("--set run.time_step=0.01 --out " + directory.string(), log), 2);
    EXPECT_NE(read_file(log).find("unstable"), std::string::npos) << read_file(log);
}

// An invalid config is an input error, refused before anything runs: exit status 2 (DESIGN.md,
// "Exit codes of every command"), with the key in the message.
TEST(PourCommand, InvalidConfigExitsWithTwo) {
    const auto directory = fresh_directory("invalid");
    const auto log = directory.string() + ".out";
    EXPECT_EQ(run("--set particles.aspect_ratio=100 --out " + directory.string(), log), 2);
    EXPECT_NE(read_file(log).find("particles.aspect_ratio"), std::string::npos) << read_file(log);
    EXPECT_FALSE(std::filesystem::exists(directory / "log.txt"));
}

// A directory given as the case file is refused naming it (it read as an empty config, so the
// defaults ran): exit status 2, and nothing is poured.
TEST(PourCommand, DirectoryAsTheCaseFileIsRefused) {
    const auto directory = fresh_directory("case_is_a_directory");
    const auto case_directory = fresh_directory("a_directory");
    std::filesystem::create_directories(case_directory);
    const auto log = directory.string() + ".out";
    EXPECT_EQ(run(case_directory.string() + " --out " + directory.string(), log), 2);
    EXPECT_NE(read_file(log).find(case_directory.string() + ": is a directory, not a config file"),
              std::string::npos)
        << read_file(log);
    EXPECT_FALSE(std::filesystem::exists(directory / "log.txt"));
    std::filesystem::remove_all(case_directory);
}

// Particles that random insertion cannot place in the box are an input error: exit status 2
// (DESIGN.md; it was 1), with the advice of what to change.
TEST(PourCommand, ParticlesThatDoNotFitAreRefused) {
    const auto directory = fresh_directory("crowded");
    const auto log = directory.string() + ".out";
    EXPECT_EQ(run("--set particles.count=150 --set box.width_x=0.05 --set box.width_y=0.05 "
                  "--set box.height=0.1 --out " +
                      directory.string(),
                  log),
              2);
    EXPECT_NE(read_file(log).find("of 150 particles"), std::string::npos) << read_file(log);
    EXPECT_NE(read_file(log).find("raise box.height or lower particles.count"), std::string::npos)
        << read_file(log);
}

// A count whose memory is more than the machine has: refused before anything is allocated,
// naming the key and both numbers (the estimate and MemAvailable), in the message and in
// log.txt, exit 2. 10^9 particles need terabytes at any estimate; the box is large enough for
// them, so that the check that they fit passes.
TEST(PourCommand, CountBeyondTheAvailableMemoryIsRefusedWithBothNumbers) {
    const auto directory = fresh_directory("too_many");
    const auto log = directory.string() + ".out";
    EXPECT_EQ(run("--set particles.count=1000000000 --set box.width_x=20 --set box.width_y=20 "
                  "--set box.height=10 --out " +
                      directory.string(),
                  log),
              2);
    const std::string text = read_file(log);
    EXPECT_NE(text.find("particles.count = 1000000000 needs about"), std::string::npos) << text;
    EXPECT_NE(text.find("GB available (MemAvailable in /proc/meminfo)"), std::string::npos) << text;
    EXPECT_NE(read_file(directory / "log.txt").find("needs about"), std::string::npos);
    EXPECT_FALSE(std::filesystem::exists(directory / "packing.csv"));
}

// Memory that runs out all the same (the estimate is a lower one, and other processes take
// memory too): simulated with an address-space limit (ulimit -v, 150 MB) under which the
// particle arrays of 10^6 cylinders cannot be allocated while the estimate (3.7 GB), against the
// machine's MemAvailable, lets them through. A clear line on stderr and in log.txt, exit 1,
// instead of an abort with a bare std::bad_alloc.
TEST(PourCommand, OutOfMemoryIsALineInTheLogAndExitOne) {
    const auto directory = fresh_directory("out_of_memory");
    const auto log = directory.string() + ".out";
    const std::string command = "ulimit -v 150000; " + std::string(CYLPACK_BINARY) +
                                " pour --set particles.count=1000000 --set box.width_x=2 "
                                "--set box.width_y=2 --set box.height=2 --threads 1 --out " +
                                directory.string() + " > " + log + " 2>&1";
    const int status = std::system(("sh -c '" + command + "'").c_str());
    ASSERT_TRUE(WIFEXITED(status)) << read_file(log);
    EXPECT_EQ(WEXITSTATUS(status), 1) << read_file(log);
    const std::string message = "out of memory (std::bad_alloc) with particles.count = 1000000";
    EXPECT_NE(read_file(log).find(message), std::string::npos) << read_file(log);
    EXPECT_NE(read_file(directory / "log.txt").find(message), std::string::npos);
    EXPECT_EQ(read_file(log).find("terminate called"), std::string::npos) << read_file(log);
}

// The names of the files in directory (not recursive), sorted.
std::vector<std::string> file_names(const std::filesystem::path& directory) {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(directory))
        names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

// A disk that fills up during the analysis at the end of a pour, simulated without root: the
// analysis writes each file through "<name>.tmp", and rdf_local.csv.tmp is made beforehand a
// symbolic link to /dev/full, where every write fails with ENOSPC ("No space left on device"),
// while the files before it (density_profile.csv, rdf.csv) are written. The pour exits 1 (a part
// it was asked to do failed), says what failed on stderr and in summary.json, and leaves none
// of the analysis (no analysis.json, no curve written before the failure) and no .tmp file;
// the run's own files are complete.
TEST(PourCommand, DiskFullDuringTheAnalysisFailsThePourAndLeavesNothingPartial) {
    const auto directory = fresh_directory("disk_full_analysis");
    std::filesystem::create_directories(directory);
    std::filesystem::create_symlink("/dev/full", directory / "rdf_local.csv.tmp");
    const auto log = directory.string() + ".out";
    EXPECT_EQ(run("--set particles.count=60 --set box.width_x=0.035 --set box.width_y=0.035 "
                  "--set box.height=0.3 --set run.max_time=0.5 --set output.vtk_frames=false "
                  "--threads 1 --no-report --out " +
                      directory.string(),
                  log),
              1)
        << read_file(log);
    const std::string text = read_file(log);
    const std::string failure = "the analysis failed: cannot write " +
                                (directory / "rdf_local.csv.tmp").string() +
                                ": No space left on device";
    EXPECT_NE(text.find("cylpack pour: " + failure), std::string::npos) << text;
    EXPECT_EQ(text.find("cylpack report:"), std::string::npos) << text;
    const auto summary = nlohmann::json::parse(read_file(directory / "summary.json"));
    EXPECT_EQ(summary.value("analysis_error", ""), failure);
    EXPECT_EQ(summary["particle_count"], 60);
    const std::vector<std::string> names = file_names(directory);
    for (const std::string& name : names) {
        EXPECT_FALSE(name.ends_with(".tmp")) << name;
        EXPECT_NE(name, "analysis.json");
        EXPECT_NE(name, "density_profile.csv");
        EXPECT_NE(name, "rdf.csv");
        EXPECT_NE(name, "rdf_local.csv");
    }
    EXPECT_TRUE(std::filesystem::exists(directory / "packing.csv"));
    std::size_t rows = 0;
    std::istringstream packing(read_file(directory / "packing.csv"));
    for (std::string line; std::getline(packing, line);) ++rows;
    EXPECT_EQ(rows, 61u);
}

// A disk that fills up while the report at the end of the pour is written, simulated as above
// with report/bed_side.pov.tmp a symbolic link to /dev/full: the pour exits 1, summary.json's
// report_error and log.txt say that the report failed, and stderr which file; the analysis,
// which was written, stays.
TEST(PourCommand, DiskFullDuringTheReportFailsThePourAndSaysSo) {
    if (std::system("command -v python3 > /dev/null 2>&1") != 0)
        GTEST_SKIP() << "no python3: the report is an index of the data, with no scene to write";
    const auto directory = fresh_directory("disk_full_report");
    std::filesystem::create_directories(directory / "report");
    std::filesystem::create_symlink("/dev/full", directory / "report" / "bed_side.pov.tmp");
    const auto log = directory.string() + ".out";
    EXPECT_EQ(run("--set particles.count=60 --set box.width_x=0.035 --set box.width_y=0.035 "
                  "--set box.height=0.3 --set run.max_time=0.5 --set output.vtk_frames=false "
                  "--threads 1 --out " +
                      directory.string(),
                  log),
              1)
        << read_file(log);
    const auto summary = nlohmann::json::parse(read_file(directory / "summary.json"));
    EXPECT_NE(summary.value("report_error", "").find("the report failed"), std::string::npos)
        << summary.dump(2);
    EXPECT_FALSE(summary.contains("analysis_error"));
    // The report script's own line goes to the pour's stderr (report.py writes it there).
    EXPECT_NE(
        read_file(log).find("cannot write " + (directory / "report" / "bed_side.pov.tmp").string() +
                            ": No space left on device"),
        std::string::npos)
        << read_file(log);
    EXPECT_TRUE(std::filesystem::exists(directory / "analysis.json"));
    EXPECT_FALSE(std::filesystem::exists(directory / "report" / "bed_side.pov.tmp"));
}

// A disk full when the pour writes checkpoint.bin and when it writes contacts.csv, simulated
// without root as above: "<name>.tmp" is made beforehand a symbolic link to /dev/full, where
// every write fails with ENOSPC. Each pour exits 1 naming the file and the reason (on stderr and
// in log.txt), and leaves no .tmp behind (they were left, 0 bytes or partial); a contacts.csv
// that could not be written is not there under its final name, and neither is the summary.json
// that would count it.
TEST(PourCommand, DiskFullLeavesNoTemporaryCheckpointOrContacts) {
    for (const std::string name : {"checkpoint.bin", "contacts.csv"}) {
        const auto directory = fresh_directory("disk_full_" + name);
        std::filesystem::create_directories(directory);
        std::filesystem::create_symlink("/dev/full", directory / (name + ".tmp"));
        const auto log = directory.string() + ".out";
        EXPECT_EQ(run("--set particles.count=30 --set box.width_x=0.05 --set box.width_y=0.05 "
                      "--set box.height=0.1 --set run.max_steps=200 --threads 1 --no-analysis "
                      "--out " +
                          directory.string(),
                      log),
                  1)
            << read_file(log);
        const std::string reason =
            "cannot write " + (directory / (name + ".tmp")).string() + ": No space left on device";
        const std::string text = read_file(log);
        EXPECT_NE(text.find(reason), std::string::npos) << text;
        // The run's own log says it too, not only stderr.
        const std::string run_log = read_file(directory / "log.txt");
        EXPECT_NE(run_log.find(reason), std::string::npos) << run_log;
        for (const std::string& file : file_names(directory))
            EXPECT_FALSE(file.ends_with(".tmp")) << name << ": " << file;
        if (name == "contacts.csv") {
            EXPECT_FALSE(std::filesystem::exists(directory / "contacts.csv"));
            EXPECT_FALSE(std::filesystem::exists(directory / "summary.json"));
        }
    }
}

// Two pours into one --out at once: the second is refused (exit 2, naming the directory) while
// the first goes on, and leaves the first one's files alone. The independent truth is the first
// pour itself: still running when the second has been refused (waitpid), and its config.toml
// the one it wrote (run.max_time = 1000, which the second pour does not set). Killed with
// SIGKILL, the first pour leaves no lock behind: a third pour into the directory then runs.
TEST(PourCommand, SecondPourIntoTheSameDirectoryIsRefused) {
    const auto directory = fresh_directory("locked");
    const std::string small =
        "--set particles.count=30 --set box.width_x=0.05 "
        "--set box.width_y=0.05 --set box.height=0.1 --no-analysis "
        "--set output.vtk_frames=false --set output.surface_mesh=false "
        "--set run.checkpoint_interval=0 ";
    // Runs until killed: no bed comes to rest below 1e-300 m g d_p, and 1000 s is hours of steps.
    const pid_t first =
        cylpack::testing::start_in_background(CYLPACK_BINARY,
                                              {"pour",
                                               "--set",
                                               "particles.count=30",
                                               "--set",
                                               "box.width_x=0.05",
                                               "--set",
                                               "box.width_y=0.05",
                                               "--set",
                                               "box.height=0.1",
                                               "--no-analysis",
                                               "--set",
                                               "output.vtk_frames=false",
                                               "--set",
                                               "output.surface_mesh=false",
                                               "--set",
                                               "run.checkpoint_interval=0",
                                               "--set",
                                               "run.max_time=1000",
                                               "--set",
                                               "settling.kinetic_energy_threshold=1e-300",
                                               "--out",
                                               directory.string()},
                                              directory.string() + ".first");
    ASSERT_GT(first, 0);
    // The first pour holds the lock before it writes config.toml.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!(std::filesystem::exists(directory / "config.toml")) &&
           std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ASSERT_TRUE(std::filesystem::exists(directory / "config.toml"))
        << read_file(directory.string() + ".first");

    const auto log = directory.string() + ".second";
    const int second = run(small + "--set run.max_steps=10 --out " + directory.string(), log);
    int status = 0;
    EXPECT_EQ(waitpid(first, &status, WNOHANG), 0) << "the first pour ended before the check";
    EXPECT_EQ(second, 2) << read_file(log);
    EXPECT_NE(read_file(log).find(directory.string() + " is in use by another cylpack pour"),
              std::string::npos)
        << read_file(log);
    EXPECT_NE(read_file(directory / "config.toml").find("max_time = 1000"), std::string::npos);
    EXPECT_EQ(read_file(directory / "config.toml").find("max_steps = 10\n"), std::string::npos);

    kill(first, SIGKILL);
    ASSERT_EQ(waitpid(first, &status, 0), first);
    EXPECT_TRUE(WIFSIGNALED(status)) << status;
    const auto third = directory.string() + ".third";
    EXPECT_EQ(run(small + "--set run.max_steps=10 --out " + directory.string(), third), 0)
        << read_file(third);
    std::filesystem::remove_all(directory);
}

// Every file under directory, as paths relative to it, sorted.
std::vector<std::string> listing(const std::filesystem::path& directory) {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(directory))
        if (!entry.is_directory()) names.push_back(entry.path().lexically_relative(directory));
    std::sort(names.begin(), names.end());
    return names;
}

// A finished run in --out is refused without --force (exit 2, naming summary.json), and with
// --force replaced by a run whose directory holds exactly what the same pour writes into an empty
// directory, plus the user's own files, which stay. The independent truth is that fresh pour's
// listing and packing.csv: the earlier run wrote dozens of frames, the analysis and a report where
// the new one writes 2 frames and no analysis, so any file of the old run left behind shows as
// extra.
TEST(PourCommand, FinishedRunIsReplacedOnlyWithForceAndOnlyItsFilesGo) {
    const auto directory = fresh_directory("force");
    const auto reference = fresh_directory("force_reference");
    const std::string small =
        "--set particles.count=30 --set box.width_x=0.05 "
        "--set box.width_y=0.05 --set box.height=0.1 --threads 1 ";
    const std::string old_run = small +
                                "--seed 3 --set run.max_steps=250 --no-report "
                                "--set output.frame_interval=0.0005 --out ";
    const std::string new_run = small + "--seed 4 --set run.max_steps=150 --no-analysis --out ";
    ASSERT_EQ(run(old_run + directory.string(), directory.string() + ".old"), 0)
        << read_file(directory.string() + ".old");
    ASSERT_TRUE(std::filesystem::exists(directory / "analysis.json"));
    ASSERT_TRUE(std::filesystem::exists(directory / "frames" / "particles_000020.vtp"));
    // The report's files as tools/report.py names them, and the user's own files.
    std::filesystem::create_directories(directory / "report");
    for (const char* name : {"index.html", "rdf.png", "rdf.svg", "bed_side.pov", "rdf.png.tmp"})
        cylpack::testing::write_text(directory / "report" / name, "old report");
    cylpack::testing::write_text(directory / "notes.txt", "mine");
    cylpack::testing::write_text(directory / "report" / "notes.txt", "mine too");
    cylpack::testing::write_text(directory / "packing.csv.tmp", "left by a crash");

    const std::string summary_before = read_file(directory / "summary.json");
    const auto refused = directory.string() + ".refused";
    EXPECT_EQ(run(new_run + directory.string(), refused), 2) << read_file(refused);
    EXPECT_NE(read_file(refused).find(directory.string() + " holds a finished run (" +
                                      (directory / "summary.json").string() + "); give --force"),
              std::string::npos)
        << read_file(refused);
    EXPECT_EQ(read_file(directory / "summary.json"), summary_before);

    const auto forced = directory.string() + ".forced";
    ASSERT_EQ(run(new_run + directory.string() + " --force", forced), 0) << read_file(forced);
    ASSERT_EQ(run(new_run + reference.string(), reference.string() + ".out"), 0);
    std::vector<std::string> expected = listing(reference);
    for (const char* own : {"notes.txt", "report/notes.txt"}) expected.push_back(own);
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(listing(directory), expected);
    EXPECT_EQ(read_file(directory / "packing.csv"), read_file(reference / "packing.csv"));
    EXPECT_EQ(read_file(directory / "notes.txt"), "mine");
    EXPECT_NE(read_file(directory / "log.txt").find("--force: removed"), std::string::npos);
    EXPECT_EQ(read_file(directory / "log.txt").find("seed 3"), std::string::npos)
        << "the old run's log is still there";

    // An interrupted run (checkpoint.bin without summary.json) is refused too, pointing at
    // --resume; --force and --resume do not go together (a usage error).
    std::filesystem::remove(directory / "summary.json");
    const auto interrupted = directory.string() + ".interrupted";
    EXPECT_EQ(run(new_run + directory.string(), interrupted), 2);
    EXPECT_NE(read_file(interrupted).find("holds an interrupted run"), std::string::npos)
        << read_file(interrupted);
    EXPECT_NE(read_file(interrupted).find("--resume " + directory.string()), std::string::npos);
    EXPECT_EQ(run("--resume " + directory.string() + " --force", interrupted), 2);
    std::filesystem::remove_all(directory);
    std::filesystem::remove_all(reference);
}

// A run stopped on an error (a runaway: 60 m/s into a 0.5 m box) records in summary.json the
// contacts of the state contacts.csv lists, so that the analysis's cross-check holds for it too.
// The independent truth is contacts.csv's own rows.
TEST(PourCommand, StoppedRunRecordsTheContactsItLists) {
    const auto directory = fresh_directory("stopped_counts");
    const auto log = directory.string() + ".out";
    // A run stopped on a simulation error is a run that failed: exit status 1 (DESIGN.md).
    EXPECT_EQ(run("--set particles.count=200 --set box.width_x=0.06 --set box.width_y=0.06 "
                  "--set box.height=0.5 --set insertion.initial_speed=60 --threads 1 "
                  "--no-analysis --out " +
                      directory.string(),
                  log),
              1);
    const auto summary = nlohmann::json::parse(read_file(directory / "summary.json"));
    ASSERT_EQ(summary["settle_reason"], "error") << read_file(log);
    std::size_t pairs = 0, walls = 0;
    std::istringstream rows(read_file(directory / "contacts.csv"));
    std::string line;
    std::getline(rows, line);  // the header
    while (std::getline(rows, line))
        ++(line.find(",-1,wall,") != std::string::npos ? walls : pairs);
    EXPECT_GT(pairs, 0u);
    EXPECT_EQ(summary["pair_contacts"].get<std::size_t>(), pairs);
    EXPECT_EQ(summary["wall_contacts"].get<std::size_t>(), walls);
    std::filesystem::remove_all(directory);
}

// The message at a runaway names checkpoint.bin as the last good state only where there is one.
// The independent truth is the file system: stopped at step 15 or so, before the first periodic
// checkpoint (every 0.1 s), there is none; with a checkpoint every step there is.
TEST(PourCommand, RunawayNamesCheckpointBinOnlyWhenItExists) {
    const std::string runaway =
        "--set particles.count=200 --set box.width_x=0.06 --set box.width_y=0.06 "
        "--set box.height=0.5 --set insertion.initial_speed=60 --threads 1 --no-analysis ";
    for (const bool every_step : {false, true}) {
        const auto directory = fresh_directory(every_step ? "runaway_checkpoints" : "runaway");
        const auto log = directory.string() + ".out";
        EXPECT_EQ(run(runaway + "--set run.checkpoint_interval=" + (every_step ? "1e-6" : "0.1") +
                          " --out " + directory.string(),
                      log),
                  1);
        const std::string text = read_file(log);
        ASSERT_NE(text.find("run stopped: overlap"), std::string::npos) << text;
        EXPECT_NE(text.find("state at the stop written to " +
                            (directory / "checkpoint_at_error.bin").string()),
                  std::string::npos)
            << text;
        const auto checkpoint = directory / "checkpoint.bin";
        EXPECT_EQ(std::filesystem::exists(checkpoint), every_step);
        EXPECT_EQ(
            text.find(checkpoint.string() + " keeps the last good state") != std::string::npos,
            every_step)
            << text;
        if (!every_step) {
            EXPECT_NE(text.find("no checkpoint was written before it"), std::string::npos) << text;
        }
        std::filesystem::remove_all(directory);
    }
}

}  // namespace
