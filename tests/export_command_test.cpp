// End-to-end tests of `cylpack export` through the built binary: files, messages, exit codes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "io/config.hpp"
#include "support/command.hpp"

namespace {

namespace fs = std::filesystem;
using cylpack::testing::CommandResult;
using cylpack::testing::read_text;
using cylpack::testing::run_captured;
using cylpack::testing::write_text;

constexpr const char* packing_header = "id,x,y,z,qw,qx,qy,qz,R,L,vx,vy,vz,wx,wy,wz\n";

class ExportCommand : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("cylpack_export_command_" + std::to_string(::getpid()) + "_" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    // A run directory of two cylinders in a 40 mm box: one inside, one across x = 0 (two shells).
    fs::path make_run(const std::string& packing_rows) {
        const fs::path run = dir_ / "run";
        fs::create_directories(run);
        cylpack::Config config;
        config.box.width_x = 0.04;
        config.box.width_y = 0.04;
        config.particles.count = 2;
        write_text(run / "config.toml", cylpack::to_toml(config));
        write_text(run / "packing.csv", std::string(packing_header) + packing_rows);
        return run;
    }
    fs::path good_run() {
        return make_run(
            "0,0.02,0.02,0.02,1,0,0,0,0.005,0.01,0,0,0,0,0,0\n"
            "1,0.001,0.02,0.005,1,0,0,0,0.005,0.01,0,0,0,0,0,0\n");
    }
    CommandResult run(const std::string& arguments) {
        return run_captured(CYLPACK_BINARY, arguments, dir_ / "capture");
    }
    // Appended piecewise: "'" + std::string&& trips GCC 12's false -Wrestrict (PR 105329).
    static std::string quoted(const fs::path& p) {
        std::string text = "'";
        text.append(p.string()).append("'");
        return text;
    }

    fs::path dir_;
};

// Truth: the file format's size, 84 + 50 n bytes, with n = 2 shells x 4 K triangles at K = 26
// for the whole prism and the cut one's two pieces counted by the summary line.
TEST_F(ExportCommand, WritesStlAndObjAndSaysWhat) {
    const fs::path run_dir = good_run();
    const CommandResult r = run("export " + quoted(run_dir) + " --stl " + quoted(dir_ / "bed.stl") +
                                " --obj " + quoted(dir_ / "bed.obj"));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("2 particles (1 cut by the box or the floor) as 3 closed shells"),
              std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("26 segments"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("contacts not checked: "), std::string::npos) << r.out;
    const std::string stl = read_text(dir_ / "bed.stl");
    ASSERT_GE(stl.size(), 84u);
    std::uint32_t count = 0;
    for (int b = 0; b < 4; ++b)
        count |= static_cast<std::uint32_t>(static_cast<unsigned char>(stl[80 + b])) << (8 * b);
    EXPECT_EQ(stl.size(), 84u + 50u * count);
    EXPECT_TRUE(stl.starts_with("cylpack ")) << stl.substr(0, 80);
    EXPECT_NE(stl.substr(0, 80).find("run run"), std::string::npos) << stl.substr(0, 80);
    EXPECT_NE(read_text(dir_ / "bed.obj").find("o particle_1_image_1_0"), std::string::npos);
    EXPECT_FALSE(fs::exists(dir_ / "bed.stl.tmp"));
    EXPECT_FALSE(fs::exists(dir_ / "bed.obj.tmp"));

    // --resolution and --shrink reach the mesh: K = 8 gives 4 K = 32 triangles for the whole one.
    const CommandResult coarse = run("export " + quoted(run_dir) + " --stl " +
                                     quoted(dir_ / "coarse.stl") + " --resolution 8 --shrink 0.9");
    ASSERT_EQ(coarse.status, 0) << coarse.err;
    EXPECT_NE(coarse.out.find("8 segments, shrink 0.9"), std::string::npos) << coarse.out;
}

TEST_F(ExportCommand, MissingRunOrFilesAreInputErrorsNamingThem) {
    CommandResult r =
        run("export " + quoted(dir_ / "nowhere") + " --stl " + quoted(dir_ / "a.stl"));
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("nowhere"), std::string::npos) << r.err;

    const fs::path run_dir = good_run();
    fs::remove(run_dir / "packing.csv");
    r = run("export " + quoted(run_dir) + " --stl " + quoted(dir_ / "a.stl"));
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("packing.csv: file not found"), std::string::npos) << r.err;

    fs::remove(run_dir / "config.toml");
    r = run("export " + quoted(run_dir) + " --stl " + quoted(dir_ / "a.stl"));
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("config.toml: file not found"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "a.stl"));
}

TEST_F(ExportCommand, BadPackingIsAnInputErrorWithFileAndLine) {
    const fs::path run_dir = make_run("0,0.02,0.02,0.02,1,0,0,0,-0.005,0.01,0,0,0,0,0,0\n");
    const CommandResult r = run("export " + quoted(run_dir) + " --stl " + quoted(dir_ / "a.stl"));
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("packing.csv:2:9: column 'R': must be positive"), std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "a.stl"));
}

TEST_F(ExportCommand, ValuesOutOfRangeAreUsageErrors) {
    const fs::path run_dir = good_run();
    const std::string base = "export " + quoted(run_dir) + " --stl " + quoted(dir_ / "a.stl");
    for (const std::string shrink : {"0", "-0.5", "1.5", "nan", "abc"}) {
        const CommandResult r = run(base + " --shrink " + shrink);
        EXPECT_EQ(r.status, 2) << shrink;
        EXPECT_NE(r.err.find("shrink"), std::string::npos) << shrink << ": " << r.err;
    }
    for (const std::string k : {"2", "-1", "100001", "x"}) {
        const CommandResult r = run(base + " --resolution " + k);
        EXPECT_EQ(r.status, 2) << k;
        EXPECT_NE(r.err.find("resolution"), std::string::npos) << k << ": " << r.err;
    }
    const CommandResult none = run("export " + quoted(run_dir));
    EXPECT_EQ(none.status, 2);
    EXPECT_NE(none.err.find("--stl"), std::string::npos) << none.err;
    EXPECT_FALSE(fs::exists(dir_ / "a.stl"));
}

// A write that fails is a failed run (1), and the message names the file; nothing half-written.
TEST_F(ExportCommand, FailedWriteExitsWithOneNamingTheFile) {
    const fs::path run_dir = good_run();
    const fs::path missing = dir_ / "no_such_directory" / "bed.stl";
    CommandResult r = run("export " + quoted(run_dir) + " --stl " + quoted(missing));
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find(missing.string()), std::string::npos) << r.err;

    fs::create_directories(dir_ / "a_directory.stl");
    r = run("export " + quoted(run_dir) + " --stl " + quoted(dir_ / "a_directory.stl"));
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("a_directory.stl"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "a_directory.stl.tmp"));
}

}  // namespace
