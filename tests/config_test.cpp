// Run configuration: Table 2 defaults, printing and parsing back, validation messages, --set, the
// command, and the key reference (docs/config.md).
#include "io/config.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "io/vtk_writer.hpp"

namespace cylpack {
namespace {

// Problems reported for a TOML text (as if read from case.toml) and --set overrides; empty = valid.
std::vector<std::string> problems_of(std::string_view toml_text,
                                     const std::vector<std::string>& overrides = {}) {
    try {
        parse_config(toml_text, "case.toml", overrides);
    } catch (const ConfigError& error) {
        return error.problems();
    }
    return {};
}

std::vector<std::string> override_problems(const std::vector<std::string>& overrides) {
    try {
        load_config(std::nullopt, overrides);
    } catch (const ConfigError& error) {
        return error.problems();
    }
    return {};
}

// Expects exactly one problem, containing every fragment.
void expect_one_problem(const std::vector<std::string>& problems,
                        std::initializer_list<std::string_view> fragments) {
    ASSERT_EQ(problems.size(), 1u) << ::testing::PrintToString(problems);
    for (const auto fragment : fragments) {
        EXPECT_NE(problems.front().find(fragment), std::string::npos)
            << "'" << fragment << "' not in: " << problems.front();
    }
}

bool starts_with(const std::string& text, std::string_view prefix) {
    return text.starts_with(prefix);
}

// ---------------------------------------------------------------------------------------------
// Defaults

// The seed paper's Table 2 ("Simulation settings for particles and bed"): d_p = 10 mm,
// rho_p = 2500 kg/m^3, N = 10,000, bed 200 x 200 x 2000 mm, E = 1.0e7, nu = 0.30, mu_s = 0.3,
// mu_r = 0.002, mu_n = 0.3, mu_t = 0.3; L/D spans 0.15-5.5, and the default is the sphere-like 1.0.
TEST(ConfigDefaults, AreThePapersTable2) {
    const Config config;
    EXPECT_EQ(config.particles.count, 10000);
    EXPECT_EQ(config.particles.aspect_ratio, 1.0);
    EXPECT_EQ(config.particles.equivalent_diameter, 0.010);
    EXPECT_EQ(config.particles.density, 2500.0);
    EXPECT_EQ(config.material.youngs_modulus, 1.0e7);
    EXPECT_EQ(config.material.poisson_ratio, 0.30);
    EXPECT_EQ(config.material.sliding_friction, 0.3);
    EXPECT_EQ(config.material.rolling_friction, 0.002);
    EXPECT_EQ(config.material.normal_damping, 0.3);
    EXPECT_EQ(config.material.tangential_damping, 0.3);
    EXPECT_EQ(config.box.width_x, 0.200);
    EXPECT_EQ(config.box.width_y, 0.200);
    EXPECT_EQ(config.box.height, 2.000);
    EXPECT_EQ(config.run.time_step, 0.0);  // automatic
    EXPECT_EQ(config.run.threads, 0);      // all cores
}

TEST(ConfigDefaults, VtkFilesAreCompressedBinary) {
    EXPECT_EQ(Config{}.output.vtk_encoding, "binary");
    EXPECT_EQ(io::parse_vtk_encoding(Config{}.output.vtk_encoding), io::VtkEncoding::binary);
}

TEST(ConfigDefaults, AreValid) {
    EXPECT_TRUE(validate_config(Config{}).empty());
}

TEST(ConfigDefaults, LoadWithoutFileOrOverridesGivesDefaults) {
    EXPECT_EQ(load_config(std::nullopt), Config{});
    EXPECT_EQ(parse_config("", "empty.toml"), Config{});
}

TEST(ConfigDefaults, ParticleShapeIsTheEqualVolumeCylinder) {
    ParticleConfig particles;
    particles.aspect_ratio = 0.25;
    const Cylinder shape = particle_shape(particles);
    EXPECT_NEAR(volume(shape), std::numbers::pi * 1e-6 / 4.0, 1e-18);
    EXPECT_NEAR(aspect_ratio(shape), 0.25, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// The key table and the printed config

// DESIGN.md, "Contracts": scripts and the sweep rely on these names.
TEST(ConfigKeys, ContainTheContractKeys) {
    for (const auto* key :
         {"particles.count", "particles.aspect_ratio", "particles.equivalent_diameter",
          "particles.density", "material.youngs_modulus", "material.poisson_ratio",
          "material.sliding_friction", "material.rolling_friction", "material.normal_damping",
          "material.tangential_damping", "box.width_x", "box.width_y", "box.height", "run.seed",
          "run.time_step", "run.max_time", "run.threads"}) {
        EXPECT_NE(find_config_key(key), nullptr) << key;
    }
    EXPECT_EQ(find_config_key("particles.colour"), nullptr);
}

TEST(ConfigKeys, AreUniqueAndDescribed) {
    std::vector<std::string_view> names;
    for (const auto& key : config_keys()) {
        EXPECT_FALSE(key.meaning.empty()) << key.key;
        EXPECT_FALSE(key.unit.empty()) << key.key;
        EXPECT_NE(key.key.find('.'), std::string_view::npos) << key.key;
        EXPECT_EQ(std::count(names.begin(), names.end(), key.key), 0) << key.key;
        names.push_back(key.key);
    }
}

// The allowed values of output.vtk_encoding are exactly the encodings the VTK writer knows.
TEST(ConfigKeys, VtkEncodingChoicesAreTheWritersEncodings) {
    const KeyDescriptor* key = find_config_key("output.vtk_encoding");
    ASSERT_NE(key, nullptr);
    EXPECT_EQ(key->type_name(), "string");
    ASSERT_EQ(key->choices.size(), 2u);
    for (const std::string_view choice : key->choices) {
        EXPECT_TRUE(io::parse_vtk_encoding(choice).has_value()) << choice;
    }
    for (const io::VtkEncoding encoding : {io::VtkEncoding::binary, io::VtkEncoding::ascii}) {
        const std::string_view name = io::vtk_encoding_name(encoding);
        EXPECT_NE(std::find(key->choices.begin(), key->choices.end(), name), key->choices.end())
            << name;
    }
    // Only this key and container.shape (walls_test.cpp) restrict their strings.
    for (const auto& other : config_keys()) {
        if (other.key != key->key && other.key != "container.shape") {
            EXPECT_TRUE(other.choices.empty()) << other.key;
        }
    }
}

TEST(ConfigKeys, RangesDescribeThemselves) {
    EXPECT_EQ(find_config_key("particles.aspect_ratio")->range.describe(), "[0.05, 20]");
    EXPECT_EQ(find_config_key("material.poisson_ratio")->range.describe(), "(-1, 0.5)");
    EXPECT_EQ(find_config_key("particles.density")->range.describe(), "> 0");
    EXPECT_EQ(find_config_key("run.threads")->range.describe(), ">= 0");
    EXPECT_FALSE(NumericRange{}.contains(std::nan("")));
}

TEST(ConfigPrinting, EveryKeyIsPrintedUnderItsTableWithAComment) {
    const std::string text = to_toml(Config{});
    const toml::table parsed = toml::parse(std::string_view(text), std::string_view("printed"));
    std::istringstream lines(text);
    std::string line;
    std::string previous;
    std::size_t assignments = 0;
    while (std::getline(lines, line)) {
        if (!line.empty() && line.front() != '#' && line.front() != '[') {
            ++assignments;
            EXPECT_TRUE(starts_with(previous, "# ")) << "no comment above: " << line;
        }
        previous = line;
    }
    EXPECT_EQ(assignments, config_keys().size());
    for (const auto& key : config_keys()) {
        EXPECT_TRUE(parsed.at_path(key.key)) << key.key;
    }
    // Units and ranges appear in the comments, e.g. for the density.
    EXPECT_NE(text.find("# Particle density rho_p; kg/m^3, > 0\ndensity = 2500.0\n"),
              std::string::npos);
    EXPECT_NE(text.find("in (-1, 0.5)\npoisson_ratio = 0.3\n"), std::string::npos);
    // A string key with a list of values names them.
    EXPECT_NE(text.find("; \"binary\" or \"ascii\"\nvtk_encoding = \"binary\"\n"),
              std::string::npos);
}

TEST(ConfigPrinting, PrintedDefaultParsesBackToTheDefault) {
    EXPECT_EQ(parse_config(to_toml(Config{}), "default.toml"), Config{});
}

TEST(ConfigPrinting, RoundTripIsExactForAwkwardValues) {
    Config config;
    config.particles.count = 1234;
    config.particles.aspect_ratio = 0.1 + 0.2;  // 0.30000000000000004: needs all 17 digits
    config.particles.density = 2500.000000000001;
    config.material.youngs_modulus = 6.02214076e23;
    config.material.rolling_friction = 1.0e-300;
    config.run.seed = 9007199254740993;  // above 2^53: must stay an integer
    config.run.time_step = 1.0 / 3.0 * 1e-6;
    config.insertion.initial_speed = 0.0;
    config.output.directory = "runs/\"quoted\" \\ tab\there\nnewline";
    config.output.vtk_frames = false;
    config.output.vtk_encoding = "ascii";
    config.output.report = false;
    ASSERT_TRUE(validate_config(config).empty())
        << ::testing::PrintToString(validate_config(config));
    EXPECT_EQ(parse_config(to_toml(config), "resolved.toml"), config);
}

// ---------------------------------------------------------------------------------------------
// Errors in files: syntax, types, unknown names

TEST(ConfigFile, SyntaxErrorNamesFileLineAndColumn) {
    expect_one_problem(problems_of("[particles]\ncount = 5\naspect_ratio = = 2\n"),
                       {"case.toml:3:", "TOML syntax error"});
}

TEST(ConfigFile, WrongTypeNamesKeyExpectedAndGot) {
    expect_one_problem(problems_of("[particles]\ncount = \"abc\"\n"),
                       {"case.toml:2:9: particles.count: expected an integer, got string \"abc\""});
    expect_one_problem(
        problems_of("[particles]\ncount = 500.5\n"),
        {"case.toml:2:", "particles.count: expected an integer, got floating-point number 500.5"});
    expect_one_problem(problems_of("[output]\nvtk_frames = 1\n"),
                       {"case.toml:2:", "output.vtk_frames: expected a boolean, got integer 1"});
    expect_one_problem(problems_of("[box]\nwidth_x = [0.1]\n"),
                       {"box.width_x: expected a floating-point number, got an array"});
    expect_one_problem(problems_of("particles = 3\n"),
                       {"case.toml:1:", "'particles' must be a table"});
}

TEST(ConfigFile, IntegerIsAcceptedForARealKey) {
    const Config config = parse_config("[box]\nheight = 3\n", "case.toml");
    EXPECT_EQ(config.box.height, 3.0);
}

TEST(ConfigFile, UnknownKeySuggestsTheNearestKnownKey) {
    expect_one_problem(problems_of("[particles]\ncount = 500\naspect_ration = 2.0\n"),
                       {"case.toml:3:", "unknown key 'particles.aspect_ration'",
                        "did you mean 'particles.aspect_ratio'?"});
    // A known name in the wrong table points to the right table.
    expect_one_problem(problems_of("[box]\nseed = 3\n"),
                       {"case.toml:2:", "unknown key 'box.seed'", "did you mean 'run.seed'?"});
    expect_one_problem(problems_of("seed = 3\n"),
                       {"unknown key 'seed'", "did you mean 'run.seed'?"});
    // The table folded into the name (a habit of flat configs), in any table or none.
    expect_one_problem(
        problems_of("[run]\nparticle_count = 500\n"),
        {"case.toml:2:", "unknown key 'run.particle_count'", "did you mean 'particles.count'?"});
    expect_one_problem(problems_of("box_height = 1.0\n"),
                       {"unknown key 'box_height'", "did you mean 'box.height'?"});
    // Nothing near: no guess.
    const auto far = problems_of("[particles]\ncolour = \"red\"\n");
    expect_one_problem(far, {"case.toml:2:", "unknown key 'particles.colour'"});
    EXPECT_EQ(far.front().find("did you mean"), std::string::npos) << far.front();
}

TEST(ConfigFile, UnknownTableIsNamedWithSuggestion) {
    expect_one_problem(problems_of("[partcles]\ncount = 5\n"),
                       {"case.toml:1:", "unknown table 'partcles'", "did you mean 'particles'?"});
    expect_one_problem(problems_of("[particles.shape]\nkind = \"disk\"\n"),
                       {"case.toml:1:", "unknown table 'particles.shape'"});
}

TEST(ConfigFile, ValuesFromAFileAreRead) {
    const Config config = parse_config(
        "[particles]\naspect_ratio = 0.5\ncount = 500\n[box]\nwidth_x = 0.06\n[output]\n"
        "directory = \"runs/ar0.5\"\nvtk_frames = false\n",
        "case.toml");
    EXPECT_EQ(config.particles.aspect_ratio, 0.5);
    EXPECT_EQ(config.particles.count, 500);
    EXPECT_EQ(config.box.width_x, 0.06);
    EXPECT_EQ(config.output.directory, "runs/ar0.5");
    EXPECT_FALSE(config.output.vtk_frames);
    EXPECT_EQ(config.material, Config{}.material);
}

class ConfigOnDisk : public ::testing::Test {
  protected:
    void SetUp() override {
        directory_ = std::filesystem::temp_directory_path() /
                     ("cylpack_config_test_" +
                      std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
                      ::testing::UnitTest::GetInstance()->current_test_info()->name());
        std::filesystem::create_directories(directory_);
    }
    void TearDown() override { std::filesystem::remove_all(directory_); }
    std::filesystem::path write(const std::string& name, const std::string& text) {
        const auto path = directory_ / name;
        std::ofstream(path) << text;
        return path;
    }
    std::filesystem::path directory_;
};

TEST_F(ConfigOnDisk, ErrorsNameTheFileAndLine) {
    const auto path = write("case.toml", "[particles]\ncount = 500\naspect_ration = 2.0\n");
    try {
        load_config(path);
        FAIL() << "expected a ConfigError";
    } catch (const ConfigError& error) {
        expect_one_problem(error.problems(), {path.string() + ":3:", "'particles.aspect_ration'",
                                              "did you mean 'particles.aspect_ratio'?"});
    }
}

TEST_F(ConfigOnDisk, MissingFileIsNamed) {
    const auto path = directory_ / "absent.toml";
    try {
        load_config(path);
        FAIL() << "expected a ConfigError";
    } catch (const ConfigError& error) {
        expect_one_problem(error.problems(), {path.string(), "cannot read"});
    }
}

TEST_F(ConfigOnDisk, FileThenOverrides) {
    const auto path = write("case.toml", "[particles]\ncount = 500\naspect_ratio = 2.0\n");
    const Config config = load_config(path, {"particles.aspect_ratio=0.5"});
    EXPECT_EQ(config.particles.count, 500);
    EXPECT_EQ(config.particles.aspect_ratio, 0.5);
}

// ---------------------------------------------------------------------------------------------
// Range and consistency rules: each message names the key, the value and the reason

TEST(ConfigValidation, AspectRatioOutsideRange) {
    for (const auto* value : {"0.04", "21", "-1", "0"}) {
        expect_one_problem(override_problems({std::string("particles.aspect_ratio=") + value}),
                           {"particles.aspect_ratio = ", value, "out of range", "in [0.05, 20]"});
    }
    EXPECT_TRUE(override_problems({"particles.aspect_ratio=0.05"}).empty());
    EXPECT_TRUE(override_problems({"particles.aspect_ratio=5.5"}).empty());
}

TEST(ConfigValidation, RangeErrorInAFileNamesFileAndLine) {
    expect_one_problem(
        problems_of("[particles]\naspect_ratio = 25.0\n"),
        {"case.toml:2:16: particles.aspect_ratio = 25 is out of range: must be in [0.05, 20]"});
}

TEST(ConfigValidation, CountMustBePositive) {
    for (const auto* value : {"0", "-5"}) {
        expect_one_problem(override_problems({std::string("particles.count=") + value}),
                           {"particles.count = ", value, "must be > 0"});
    }
}

TEST(ConfigValidation, ModulusDensityDiameterMustBePositive) {
    for (const auto* key :
         {"material.youngs_modulus", "particles.density", "particles.equivalent_diameter"}) {
        for (const auto* value : {"0.0", "-1.5"}) {
            expect_one_problem(override_problems({std::string(key) + "=" + value}),
                               {std::string(key) + " = ",
                                value == std::string("0.0") ? "0" : "-1.5", "must be > 0"});
        }
    }
}

TEST(ConfigValidation, PoissonRatioInsideOpenInterval) {
    for (const auto* value : {"0.5", "-1", "0.7"}) {
        expect_one_problem(override_problems({std::string("material.poisson_ratio=") + value}),
                           {"material.poisson_ratio = ", value, "in (-1, 0.5)", "E* and G*"});
    }
    EXPECT_TRUE(override_problems({"material.poisson_ratio=0.49"}).empty());
    EXPECT_TRUE(override_problems({"material.poisson_ratio=-0.5"}).empty());
}

TEST(ConfigValidation, FrictionAndDampingNotNegative) {
    for (const auto* key : {"material.sliding_friction", "material.rolling_friction",
                            "material.normal_damping", "material.tangential_damping"}) {
        expect_one_problem(override_problems({std::string(key) + "=-0.1"}),
                           {std::string(key) + " = -0.1", "must be >= 0"});
        EXPECT_TRUE(override_problems({std::string(key) + "=0"}).empty()) << key;
    }
}

TEST(ConfigValidation, TimeStepThreadsAndRunLimits) {
    expect_one_problem(override_problems({"run.time_step=-1e-6"}),
                       {"run.time_step = -1e-06", "must be >= 0"});
    expect_one_problem(override_problems({"run.threads=-1"}), {"run.threads = -1", "must be >= 0"});
    expect_one_problem(override_problems({"run.max_time=0"}), {"run.max_time = 0", "must be > 0"});
    expect_one_problem(override_problems({"run.max_steps=-3"}), {"run.max_steps = -3", ">= 0"});
    expect_one_problem(override_problems({"run.seed=-3"}), {"run.seed = -3", ">= 0"});
    expect_one_problem(override_problems({"output.frame_interval=0"}),
                       {"output.frame_interval = 0", "> 0"});
    expect_one_problem(override_problems({"settling.kinetic_energy_threshold=0"}),
                       {"settling.kinetic_energy_threshold = 0", "> 0"});
    expect_one_problem(override_problems({"insertion.initial_speed=-0.1"}),
                       {"insertion.initial_speed = -0.1", ">= 0"});
    EXPECT_TRUE(override_problems({"run.time_step=1e-6", "run.threads=4"}).empty());
}

TEST(ConfigValidation, OverlapLimitIsAFractionOfTheParticle) {
    for (const auto* value : {"0", "1.5", "-0.2"}) {
        expect_one_problem(
            override_problems({std::string("run.overlap_limit=") + value}),
            {"run.overlap_limit = ", value, "(0, 1]", "smallest particle dimension"});
    }
    EXPECT_TRUE(override_problems({"run.overlap_limit=1"}).empty());
    EXPECT_TRUE(override_problems({"run.overlap_limit=0.1"}).empty());
}

TEST(ConfigValidation, LocalDampingIsAFractionBelowOneAndItsOnsetPositive) {
    for (const auto* value : {"1", "1.5", "-0.1"}) {
        expect_one_problem(override_problems({std::string("settling.local_damping=") + value}),
                           {"settling.local_damping = ", value, "[0, 1)", "fraction of the force"});
    }
    EXPECT_TRUE(override_problems({"settling.local_damping=0"}).empty());
    EXPECT_TRUE(override_problems({"settling.local_damping=0.7"}).empty());
    expect_one_problem(override_problems({"settling.damping_onset=0"}),
                       {"settling.damping_onset = 0", "> 0"});
}

TEST(ConfigValidation, NonFiniteNumbersAreRefused) {
    expect_one_problem(problems_of("[box]\nheight = inf\n"),
                       {"case.toml:2:", "box.height = inf", "not a finite number"});
    expect_one_problem(problems_of("[material]\nyoungs_modulus = nan\n"),
                       {"material.youngs_modulus = nan", "not a finite number"});
}

// Periodic-image rule: a side must be at least twice the bounding diameter 2 sqrt(R^2 + L^2/4).
TEST(ConfigValidation, BoxNarrowerThanTwoBoundingDiameters) {
    const double bounding_diameter = 2.0 * bounding_radius(equal_volume_cylinder(0.01, 20.0));
    const auto problems = override_problems({"particles.aspect_ratio=20", "box.width_y=0.1"});
    std::ostringstream expected;
    expected.precision(6);
    expected << 2.0 * bounding_diameter;
    expect_one_problem(problems,
                       {"--set box.width_y=0.1: box.width_y = 0.1 m", "narrower than twice",
                        expected.str() + " m", "L/D = 20", "periodic image"});

    // The default width, not set by the user, is named as such.
    expect_one_problem(override_problems({"particles.equivalent_diameter=0.08",
                                          "particles.count=100", "box.width_y=0.3"}),
                       {"box.width_x = 0.2 m (default)", "periodic image"});
}

TEST(ConfigValidation, BoxOfExactlyTwoBoundingDiametersIsAccepted) {
    Config config;
    config.particles.count = 10;
    const double limit = 4.0 * bounding_radius(particle_shape(config.particles));
    config.box.width_x = limit;
    config.box.width_y = limit;
    EXPECT_TRUE(validate_config(config).empty())
        << ::testing::PrintToString(validate_config(config));
    config.box.width_x = std::nextafter(limit, 0.0);
    const auto problems = validate_config(config);
    ASSERT_EQ(problems.size(), 1u);
    EXPECT_NE(problems.front().find("box.width_x"), std::string::npos);
}

TEST(ConfigValidation, MoreParticlesThanFitAreRefusedWithTheNumbers) {
    // 10^6 equal-volume cylinders of d_p = 10 mm: 0.785398 m^3 in 0.08 m^3.
    expect_one_problem(override_problems({"particles.count=1000000"}),
                       {"--set particles.count=1000000: particles.count = 1000000", "does not fit",
                        "0.785398 m^3", "0.08 m^3"});
    // Half the box volume is the limit: 0.04 m^3 / (pi/4 1e-6 m^3) = 50929.58 particles.
    EXPECT_TRUE(override_problems({"particles.count=50929"}).empty());
    EXPECT_EQ(override_problems({"particles.count=50930"}).size(), 1u);
}

TEST(ConfigValidation, FillRegionMustHoldAParticle) {
    expect_one_problem(
        override_problems({"insertion.fill_bottom=1.995"}),
        {"insertion.fill_bottom = 1.995 m", "box.height = 2 m (default)", "bounding diameter"});
}

TEST(ConfigValidation, VtkEncodingIsBinaryOrAscii) {
    EXPECT_EQ(load_config(std::nullopt, {"output.vtk_encoding=ascii"}).output.vtk_encoding,
              "ascii");
    EXPECT_EQ(
        parse_config("[output]\nvtk_encoding = \"binary\"\n", "case.toml").output.vtk_encoding,
        "binary");
    expect_one_problem(override_problems({"output.vtk_encoding=bin"}),
                       {"--set output.vtk_encoding=bin: output.vtk_encoding = \"bin\" is not "
                        "allowed: must be \"binary\" or \"ascii\""});
    expect_one_problem(override_problems({"output.vtk_encoding=ASCII"}),
                       {"output.vtk_encoding = \"ASCII\" is not allowed"});
    expect_one_problem(problems_of("[output]\nvtk_encoding = \"xml\"\n"),
                       {"case.toml:2:16: output.vtk_encoding = \"xml\" is not allowed: must be "
                        "\"binary\" or \"ascii\""});
    expect_one_problem(problems_of("[output]\nvtk_encoding = 1\n"),
                       {"case.toml:2:", "output.vtk_encoding: expected a string, got integer 1"});
    Config config;
    config.output.vtk_encoding = "";
    const auto problems = validate_config(config);
    ASSERT_EQ(problems.size(), 1u);
    EXPECT_TRUE(starts_with(problems.front(), "output.vtk_encoding = \"\"")) << problems.front();
    EXPECT_NE(problems.front().find("is not allowed"), std::string::npos) << problems.front();
}

TEST(ConfigValidation, ValidateConfigNamesKeyWithoutOrigin) {
    Config config;
    config.material.poisson_ratio = 0.6;
    const auto problems = validate_config(config);
    ASSERT_EQ(problems.size(), 1u);
    EXPECT_TRUE(starts_with(problems.front(), "material.poisson_ratio = 0.6")) << problems.front();
}

TEST(ConfigValidation, AllProblemsAreReportedTogether) {
    try {
        parse_config(
            "[particles]\ncount = \"abc\"\naspect_ration = 2\n[material]\npoisson_ratio = 0.5\n",
            "case.toml", {"run.threads=-2", "box.widht_x=0.1", "particles.density=0"});
        FAIL() << "expected a ConfigError";
    } catch (const ConfigError& error) {
        const auto& problems = error.problems();
        ASSERT_EQ(problems.size(), 6u) << ::testing::PrintToString(problems);
        const std::string what = error.what();
        EXPECT_NE(what.find("6 problems"), std::string::npos) << what;
        for (const auto* fragment :
             {"case.toml:2:9: particles.count", "case.toml:3:1: unknown key",
              "case.toml:5:17: material.poisson_ratio = 0.5", "run.threads = -2",
              "did you mean 'box.width_x'?", "particles.density = 0"}) {
            EXPECT_NE(what.find(fragment), std::string::npos) << fragment << " not in " << what;
        }
    }
}

// ---------------------------------------------------------------------------------------------
// --set overrides

TEST(ConfigOverrides, ApplyInOrderWithTypedValues) {
    const Config config = load_config(
        std::nullopt, {"particles.count=500", "box.width_x=0.06", "box.width_y = 1",
                       "output.vtk_frames=false", "output.directory=runs/ar0.5",
                       "particles.count=600", "run.seed=42", "material.sliding_friction=5e-1"});
    EXPECT_EQ(config.particles.count, 600);  // the later --set wins
    EXPECT_EQ(config.box.width_x, 0.06);
    EXPECT_EQ(config.box.width_y, 1.0);
    EXPECT_FALSE(config.output.vtk_frames);
    EXPECT_EQ(config.output.directory, "runs/ar0.5");
    EXPECT_EQ(config.run.seed, 42);
    EXPECT_EQ(config.material.sliding_friction, 0.5);
}

TEST(ConfigOverrides, StringsMayBeQuotedTomlStrings) {
    EXPECT_EQ(load_config(std::nullopt, {"output.directory=\"a=b c\""}).output.directory, "a=b c");
    EXPECT_EQ(load_config(std::nullopt, {"output.directory="}).output.directory, "");
}

TEST(ConfigOverrides, MalformedOverridesAreNamed) {
    expect_one_problem(override_problems({"particles.count"}),
                       {"--set particles.count", "expected key=value"});
    expect_one_problem(override_problems({"=5"}), {"--set =5", "no key"});
    expect_one_problem(override_problems({"particles.cont=5"}),
                       {"--set particles.cont=5", "unknown key 'particles.cont'",
                        "did you mean 'particles.count'?"});
    expect_one_problem(
        override_problems({"particles.count=abc"}),
        {"--set particles.count=abc", "particles.count: expected an integer, got 'abc'"});
    expect_one_problem(override_problems({"particles.count=2.5"}),
                       {"particles.count: expected an integer, got floating-point number 2.5"});
    expect_one_problem(override_problems({"output.vtk_frames=yes"}),
                       {"output.vtk_frames: expected a boolean, got 'yes'"});
    // One --set sets one key: no smuggled second assignment.
    expect_one_problem(override_problems({"particles.count=5\nrun.seed=3"}),
                       {"expected an integer"});
}

// ---------------------------------------------------------------------------------------------
// `cylpack config` through the real binary

struct CommandResult {
    int status = -1;
    std::string output;
};

CommandResult run_command(const std::string& arguments) {
    const std::string command = std::string("\"") + CYLPACK_BINARY + "\" " + arguments + " 2>&1";
    CommandResult result;
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) return result;
    std::array<char, 4096> buffer{};
    std::size_t read = 0;
    while ((read = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) {
        result.output.append(buffer.data(), read);
    }
    result.status = pclose(pipe);
    return result;
}

TEST(ConfigCommand, PrintsValidTomlThatParsesBackToTheDefault) {
    const CommandResult result = run_command("config");
    ASSERT_EQ(result.status, 0) << result.output;
    EXPECT_NO_THROW(toml::parse(std::string_view(result.output), std::string_view("stdout")));
    EXPECT_EQ(parse_config(result.output, "stdout"), Config{});
    EXPECT_EQ(result.output, to_toml(Config{}));
}

TEST_F(ConfigOnDisk, CommandWritesOutputFileAndResolvesOverrides) {
    const auto path = directory_ / "default.toml";
    const CommandResult written = run_command("config --output \"" + path.string() + "\"");
    ASSERT_EQ(written.status, 0) << written.output;
    EXPECT_EQ(load_config(path), Config{});

    // A case file followed by --set, in either order, prints the resolved config.
    const auto case_path = write("case.toml", "[particles]\naspect_ratio = 2.0\n");
    const CommandResult resolved = run_command("config --set particles.count=500 \"" +
                                               case_path.string() + "\" --set box.width_x=0.06");
    ASSERT_EQ(resolved.status, 0) << resolved.output;
    const Config config = parse_config(resolved.output, "stdout");
    EXPECT_EQ(config.particles.aspect_ratio, 2.0);
    EXPECT_EQ(config.particles.count, 500);
    EXPECT_EQ(config.box.width_x, 0.06);
}

// A directory opens as an empty stream, which parsed as the default config; the independent
// truth is the file system's own kind of the path (a directory made here).
TEST_F(ConfigOnDisk, DirectoryIsNotAConfigFile) {
    const auto path = directory_ / "a_directory";
    std::filesystem::create_directories(path);
    try {
        load_config(path);
        FAIL() << "expected a ConfigError";
    } catch (const ConfigError& error) {
        expect_one_problem(error.problems(), {path.string() + ": is a directory"});
    }
    const CommandResult printed = run_command("config \"" + path.string() + "\"");
    EXPECT_EQ(WEXITSTATUS(printed.status), 2);
    EXPECT_NE(printed.output.find(path.string() + ": is a directory, not a config file"),
              std::string::npos)
        << printed.output;
}

// `config` judges run.time_step as `pour` does (it said "validated" for a step pour refuses):
// the independent truth is pour's own verdict on the same --set, whose reason config must give
// word for word, with where the step came from (the --set, or the case file).
TEST_F(ConfigOnDisk, TimeStepThatPourRefusesIsRefused) {
    const CommandResult config = run_command("config --set run.time_step=1.0");
    EXPECT_EQ(WEXITSTATUS(config.status), 2) << config.output;
    const std::string prefix = "cylpack config: --set run.time_step=1.0: run.time_step refused: ";
    const auto at = config.output.find(prefix);
    ASSERT_NE(at, std::string::npos) << config.output;
    const std::string reason = config.output.substr(at + prefix.size());

    const auto out = directory_ / "run";
    const CommandResult pour =
        run_command("pour --set run.time_step=1.0 --out \"" + out.string() + "\"");
    EXPECT_EQ(WEXITSTATUS(pour.status), 2) << pour.output;
    EXPECT_NE(
        pour.output.find("cylpack pour: --set run.time_step=1.0: run.time_step refused: " + reason),
        std::string::npos)
        << pour.output << "\nconfig said: " << reason;

    const auto path = write("case.toml", "[run]\ntime_step = 1.0\n");
    const CommandResult from_file = run_command("config \"" + path.string() + "\"");
    EXPECT_EQ(WEXITSTATUS(from_file.status), 2);
    EXPECT_NE(from_file.output.find("cylpack config: " + path.string() +
                                    ": run.time_step refused: time step 1.000e+00 s is unstable"),
              std::string::npos)
        << from_file.output;
    // A step pour accepts is printed as before.
    EXPECT_EQ(WEXITSTATUS(run_command("config --set run.time_step=1e-5").status), 0);
}

// An invalid config is an input error: exit status 2 (DESIGN.md, "Exit codes of every command").
TEST(ConfigCommand, BadConfigFailsWithTheMessage) {
    const CommandResult result = run_command("config --set particles.aspect_ration=2");
    EXPECT_EQ(WEXITSTATUS(result.status), 2);
    EXPECT_NE(result.output.find("did you mean 'particles.aspect_ratio'?"), std::string::npos)
        << result.output;
}

// ---------------------------------------------------------------------------------------------
// The key reference, `cylpack config --markdown` and docs/config.md

// One key row of the Markdown reference, with the `## table` heading it stands under.
struct ReferenceRow {
    std::string table;
    std::vector<std::string> cells;  // key, unit, default, allowed, meaning; escapes kept
};

std::vector<ReferenceRow> reference_rows(const std::string& markdown) {
    std::vector<ReferenceRow> rows;
    std::istringstream lines(markdown);
    std::string table;
    for (std::string line; std::getline(lines, line);) {
        if (line.starts_with("## ")) table = line.substr(3);
        if (!line.starts_with("| `")) continue;
        ReferenceRow row{table, {}};
        std::string cell;
        for (std::size_t k = 1; k < line.size(); ++k) {  // split on '|' that is not "\|"
            if (line[k] == '|' && line[k - 1] != '\\') {
                const auto begin = cell.find_first_not_of(' ');
                const auto end = cell.find_last_not_of(' ');
                row.cells.push_back(
                    begin == std::string::npos ? "" : cell.substr(begin, end - begin + 1));
                cell.clear();
            } else {
                cell += line[k];
            }
        }
        rows.push_back(std::move(row));
    }
    return rows;
}

// The text between the first pair of backticks, "" when there is none.
std::string first_code_span(const std::string& cell) {
    const auto open = cell.find('`');
    const auto close = cell.find('`', open + 1);
    return open == std::string::npos || close == std::string::npos
               ? ""
               : cell.substr(open + 1, close - open - 1);
}

std::string read_text_file(const std::filesystem::path& path) {
    std::ifstream stream(path, std::ios::binary);
    std::ostringstream text;
    text << stream.rdbuf();
    return text.str();
}

// The first line where two texts differ, both versions, for a failure message.
std::string first_difference(const std::string& expected, const std::string& actual) {
    std::istringstream a(expected), b(actual);
    std::string line_a, line_b;
    for (int line = 1;; ++line) {
        const bool more_a = static_cast<bool>(std::getline(a, line_a));
        const bool more_b = static_cast<bool>(std::getline(b, line_b));
        if (!more_a && !more_b) return "the texts differ only in their line endings";
        if (!more_a || !more_b || line_a != line_b) {
            return "first difference at line " + std::to_string(line) +
                   ":\n  generated: " + (more_a ? line_a : "(end of text)") +
                   "\n  docs/config.md: " + (more_b ? line_b : "(end of file)");
        }
    }
}

// docs/config.md is what the command prints, byte for byte: a key added to or changed in the
// key table fails here until the file is regenerated.
TEST(ConfigReference, DocsConfigMdIsWhatTheCommandPrints) {
    const CommandResult result = run_command("config --markdown");
    ASSERT_EQ(result.status, 0) << result.output;
    const std::filesystem::path committed =
        std::filesystem::path(CYLPACK_SOURCE_DIR) / "docs" / "config.md";
    ASSERT_TRUE(std::filesystem::exists(committed)) << committed;
    const std::string file = read_text_file(committed);
    EXPECT_TRUE(result.output == file)
        << "docs/config.md is stale: it must be exactly what `cylpack config --markdown` "
           "prints. Regenerate it with\n  cd "
        << CYLPACK_SOURCE_DIR << " && " << CYLPACK_BINARY
        << " config --markdown --output docs/config.md\n"
        << first_difference(result.output, file);
}

TEST_F(ConfigOnDisk, MarkdownGoesToTheOutputFileToo) {
    const auto path = directory_ / "config.md";
    const CommandResult written =
        run_command("config --markdown --output \"" + path.string() + "\"");
    ASSERT_EQ(written.status, 0) << written.output;
    EXPECT_EQ(written.output, "");
    EXPECT_EQ(read_text_file(path), run_command("config --markdown").output);
}

// It documents the defaults, so a case file or --set has no place beside it; and --help says so.
TEST(ConfigReference, MarkdownRefusesACaseFileOrSetAndIsInTheHelp) {
    const CommandResult with_set = run_command("config --markdown --set particles.count=5");
    EXPECT_NE(with_set.status, 0);
    EXPECT_NE(with_set.output.find("excludes"), std::string::npos) << with_set.output;
    const CommandResult with_file = run_command("config --markdown case.toml");
    EXPECT_NE(with_file.status, 0);
    EXPECT_NE(with_file.output.find("excludes"), std::string::npos) << with_file.output;
    const CommandResult help = run_command("config --help");
    EXPECT_EQ(help.status, 0);
    EXPECT_NE(help.output.find("--markdown"), std::string::npos) << help.output;
    EXPECT_NE(help.output.find("docs/config.md"), std::string::npos) << help.output;
}

TEST(ConfigReference, ListsEveryKeyOnceUnderItsTable) {
    const auto rows = reference_rows(config_reference_markdown());
    ASSERT_EQ(rows.size(), config_keys().size());
    for (const KeyDescriptor& key : config_keys()) {
        const std::string name = "`" + std::string(key.key) + "`";
        const auto count = std::count_if(rows.begin(), rows.end(), [&](const ReferenceRow& r) {
            return !r.cells.empty() && r.cells[0] == name;
        });
        EXPECT_EQ(count, 1) << key.key;
        for (const ReferenceRow& row : rows) {
            if (row.cells.empty() || row.cells[0] != name) continue;
            EXPECT_EQ(row.table, key.table()) << key.key;
            ASSERT_EQ(row.cells.size(), 5u)
                << key.key << ": " << ::testing::PrintToString(row.cells);
            EXPECT_FALSE(row.cells[4].empty()) << key.key << " has no meaning";
        }
    }
}

// The default column, read as TOML by the config parser, is the default configuration.
TEST(ConfigReference, DefaultsReadBackAsTheDefaults) {
    std::string toml_text;
    std::string table;
    for (const ReferenceRow& row : reference_rows(config_reference_markdown())) {
        ASSERT_GE(row.cells.size(), 3u);
        const std::string key = first_code_span(row.cells[0]);
        const std::string value = first_code_span(row.cells[2]);
        ASSERT_FALSE(value.empty()) << key;
        if (row.table != table) toml_text += "[" + (table = row.table) + "]\n";
        toml_text += key.substr(key.find('.') + 1) + " = " + value + "\n";
    }
    EXPECT_EQ(parse_config(toml_text, "docs/config.md"), Config{}) << toml_text;
}

// A documented bound, as the reference writes it: "> 0", ">= 0", "[0.05, 20]", "(-1, 0.5)".
struct DocumentedRange {
    std::optional<double> min, max;
    bool min_open = false, max_open = false;
};

std::optional<DocumentedRange> parse_documented_range(const std::string& text) {
    DocumentedRange range;
    const auto number = [](const std::string& t) { return std::stod(t); };
    if (text.starts_with(">= ")) {
        range.min = number(text.substr(3));
    } else if (text.starts_with("> ")) {
        range.min = number(text.substr(2));
        range.min_open = true;
    } else if (text.starts_with("<= ")) {
        range.max = number(text.substr(3));
    } else if (text.starts_with("< ")) {
        range.max = number(text.substr(2));
        range.max_open = true;
    } else if ((text.front() == '[' || text.front() == '(') &&
               (text.back() == ']' || text.back() == ')') && text.find(", ") != std::string::npos) {
        const auto comma = text.find(", ");
        range.min = number(text.substr(1, comma - 1));
        range.max = number(text.substr(comma + 2, text.size() - comma - 3));
        range.min_open = text.front() == '(';
        range.max_open = text.back() == ')';
    } else {
        return std::nullopt;
    }
    return range;
}

bool out_of_range_reported(std::string_view key, const std::string& value) {
    for (const auto& problem : override_problems({std::string(key) + "=" + value})) {
        if (problem.find(std::string(key) + " = ") != std::string::npos &&
            problem.find("is out of range") != std::string::npos)
            return true;
    }
    return false;
}

// The shortest text that reads back as value, spelled as TOML: "0.0", "2e-06", "20.00002".
std::string toml_number(double value, bool integer) {
    if (integer) return std::to_string(static_cast<long long>(value));
    std::array<char, 64> buffer{};
    const auto end = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value).ptr;
    std::string text(buffer.data(), end);
    if (text.find_first_of(".e") == std::string::npos) text += ".0";
    return text;
}

// The allowed column is what validation enforces: at each documented bound and a step beyond it,
// --set is refused as out of range exactly where the reference says the value is not allowed.
TEST(ConfigReference, AllowedRangesAreWhatValidationEnforces) {
    int checked_bounds = 0;
    for (const ReferenceRow& row : reference_rows(config_reference_markdown())) {
        const std::string key = first_code_span(row.cells[0]);
        const KeyDescriptor* descriptor = find_config_key(key);
        ASSERT_NE(descriptor, nullptr) << key;
        const bool integer = std::holds_alternative<FieldAccess<std::int64_t>>(descriptor->field);
        const bool real = std::holds_alternative<FieldAccess<double>>(descriptor->field);
        if (!integer && !real) continue;
        const auto range = parse_documented_range(first_code_span(row.cells[3]));
        ASSERT_TRUE(range.has_value()) << key << ": allowed range not understood: " << row.cells[3];
        const auto step = [&](double bound) {
            return integer ? 1.0 : 1e-6 * std::max(1.0, std::fabs(bound));
        };
        const auto expect = [&](double value, bool allowed) {
            EXPECT_EQ(out_of_range_reported(key, toml_number(value, integer)), !allowed)
                << key << " = " << toml_number(value, integer) << " is documented as "
                << (allowed ? "allowed" : "not allowed") << " (" << row.cells[3] << ")";
        };
        if (range->min) {
            expect(*range->min, !range->min_open);
            expect(*range->min - step(*range->min), false);
            expect(*range->min + step(*range->min), true);
            ++checked_bounds;
        } else {
            expect(integer ? -1.0e12 : -1.0e300, true);
        }
        if (range->max) {
            expect(*range->max, !range->max_open);
            expect(*range->max + step(*range->max), false);
            expect(*range->max - step(*range->max), true);
            ++checked_bounds;
        } else {
            expect(integer ? 1.0e12 : 1.0e300, true);
        }
    }
    // Every numeric key of the table has a lower bound, and some an upper one.
    EXPECT_GT(checked_bounds, static_cast<int>(config_keys().size()) / 2);
}

// A string key's allowed values, as the reference lists them, are what validation accepts; any
// other value is refused.
TEST(ConfigReference, AllowedValuesOfAStringKeyAreWhatValidationEnforces) {
    int checked_keys = 0;
    for (const ReferenceRow& row : reference_rows(config_reference_markdown())) {
        const std::string key = first_code_span(row.cells[0]);
        const KeyDescriptor* descriptor = find_config_key(key);
        ASSERT_NE(descriptor, nullptr) << key;
        if (descriptor->choices.empty()) continue;
        std::vector<std::string> documented;
        for (std::size_t open = row.cells[3].find('`'); open != std::string::npos;) {
            const std::size_t close = row.cells[3].find('`', open + 1);
            ASSERT_NE(close, std::string::npos) << row.cells[3];
            documented.push_back(row.cells[3].substr(open + 1, close - open - 1));
            open = row.cells[3].find('`', close + 1);
        }
        ASSERT_EQ(documented.size(), descriptor->choices.size()) << row.cells[3];
        for (const std::string& value : documented) {
            EXPECT_TRUE(override_problems({key + "=" + value}).empty()) << key << " = " << value;
        }
        EXPECT_FALSE(override_problems({key + "=\"not one of them\""}).empty()) << key;
        ++checked_keys;
    }
    EXPECT_EQ(checked_keys, 2);  // output.vtk_encoding, container.shape
}

// Prose that Markdown would take for markup is escaped, so that "E* and G*" and "<CN>" show as
// written.
TEST(ConfigReference, MarkupInTheProseIsEscaped) {
    const std::string markdown = config_reference_markdown();
    EXPECT_EQ(markdown.find("<CN>"), std::string::npos);
    EXPECT_NE(markdown.find("&lt;CN>"), std::string::npos);
    EXPECT_EQ(markdown.find("runs/<timestamp>"), std::string::npos);
    EXPECT_NE(markdown.find("E\\* and G\\*"), std::string::npos);
    EXPECT_NE(markdown.find("-1 < nu < 0.5"), std::string::npos);  // no tag: left as written
}

}  // namespace
}  // namespace cylpack
