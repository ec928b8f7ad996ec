// Checkpoints: an interrupted and resumed run gives the bits of an uninterrupted one, in the
// engine and through `cylpack pour --resume`; corrupt or mismatched checkpoints are refused.
#include "io/checkpoint.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "engine/simulation.hpp"
#include "io/config.hpp"
#include "io/run_output.hpp"
#include "io/simulation_config.hpp"

namespace cylpack {
namespace {

// 50 particles packed tightly enough (30 % of the fill region in bounding spheres) that pair and
// floor contacts, with tangential history, exist by the checkpoint step.
Config pour_config() {
    Config config;
    config.particles.count = 50;
    config.box.width_x = 0.05;
    config.box.width_y = 0.05;
    config.box.height = 0.1;
    config.run.threads = 2;
    return config;
}

SimulationSettings settings_of(const Config& config) {
    return simulation_settings(config, choose_time_step(config));
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

bool same_bits(Vec3 a, Vec3 b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

bool same_bits(double a, double b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

bool same_geometry(const ContactGeometry& a, const ContactGeometry& b) {
    return a.touching == b.touching && a.scenario == b.scenario &&
           same_bits(a.overlap, b.overlap) && same_bits(a.normal, b.normal) &&
           same_bits(a.point, b.point);
}

bool same_force(const ContactForce& a, const ContactForce& b) {
    return same_bits(a.force_on_i, b.force_on_i) && same_bits(a.torque_on_i, b.torque_on_i) &&
           same_bits(a.torque_on_j, b.torque_on_j) &&
           same_bits(a.history.tangential_displacement, b.history.tangential_displacement) &&
           same_bits(a.normal_force, b.normal_force) &&
           same_bits(a.tangential_force, b.tangential_force) && a.sliding == b.sliding;
}

void expect_same_state(const Simulation& a, const Simulation& b) {
    ASSERT_EQ(a.step_count(), b.step_count());
    EXPECT_TRUE(same_bits(a.positions(), b.positions()));
    EXPECT_TRUE(same_bits(a.velocities(), b.velocities()));
    EXPECT_TRUE(same_bits(a.orientations(), b.orientations()));
    EXPECT_TRUE(same_bits(a.angular_momenta(), b.angular_momenta()));
    EXPECT_TRUE(same_bits(a.angular_velocities(), b.angular_velocities()));
    EXPECT_TRUE(same_bits(a.forces(), b.forces()));
    EXPECT_TRUE(same_bits(a.torques(), b.torques()));
    ASSERT_EQ(a.pair_contacts().size(), b.pair_contacts().size());
    for (std::size_t k = 0; k < a.pair_contacts().size(); ++k) {
        const PairContact& x = a.pair_contacts()[k];
        const PairContact& y = b.pair_contacts()[k];
        EXPECT_EQ(x.i, y.i);
        EXPECT_EQ(x.j, y.j);
        EXPECT_TRUE(same_geometry(x.geometry, y.geometry)) << "pair contact " << k;
        EXPECT_TRUE(same_bits(x.history_before.tangential_displacement,
                              y.history_before.tangential_displacement));
        EXPECT_TRUE(same_force(x.force, y.force)) << "pair contact " << k;
    }
    ASSERT_EQ(a.wall_contacts().size(), b.wall_contacts().size());
    for (std::size_t k = 0; k < a.wall_contacts().size(); ++k) {
        const WallContact& x = a.wall_contacts()[k];
        const WallContact& y = b.wall_contacts()[k];
        EXPECT_EQ(x.particle, y.particle);
        EXPECT_EQ(x.wall, y.wall);
        EXPECT_EQ(x.feature, y.feature);
        EXPECT_TRUE(same_geometry(x.geometry, y.geometry)) << "wall contact " << k;
        EXPECT_TRUE(same_bits(x.history_before.tangential_displacement,
                              y.history_before.tangential_displacement));
        EXPECT_TRUE(same_force(x.force, y.force)) << "wall contact " << k;
    }
    EXPECT_EQ(a.neighbor_rebuilds(), b.neighbor_rebuilds());
    EXPECT_TRUE(same_bits(a.kinetic_energy(), b.kinetic_energy()));
    EXPECT_TRUE(same_bits(a.time(), b.time()));
    // Everything carried, settling detector and grid reference included, byte for byte.
    EXPECT_EQ(io::serialize_checkpoint({"", 0.0, a.state()}),
              io::serialize_checkpoint({"", 0.0, b.state()}));
}

TEST(Checkpoint, ResumedRunHasTheBitsOfTheUninterruptedOne) {
    const Config config = pour_config();
    constexpr int half = 600;
    Simulation straight(settings_of(config));
    straight.insert_particles(insertion_settings(config));
    for (int k = 0; k < 2 * half; ++k) straight.step();

    Simulation first(settings_of(config));
    first.insert_particles(insertion_settings(config));
    for (int k = 0; k < half; ++k) first.step();
    ASSERT_GT(first.pair_contacts().size(), 0u);  // history to carry across the checkpoint
    const std::string bytes = io::serialize_checkpoint({to_toml(config), 12.5, first.state()});
    const io::Checkpoint loaded = io::parse_checkpoint(bytes, "memory");
    EXPECT_EQ(loaded.config_text, to_toml(config));
    EXPECT_EQ(loaded.wall_time, 12.5);
    EXPECT_EQ(io::serialize_checkpoint(loaded), bytes);

    Simulation resumed(settings_of(config));
    resumed.restore(loaded.state);
    expect_same_state(first, resumed);
    for (int k = 0; k < half; ++k) resumed.step();
    expect_same_state(straight, resumed);
    EXPECT_EQ(io::packing_csv(straight), io::packing_csv(resumed));
    EXPECT_EQ(io::contacts_csv(straight), io::contacts_csv(resumed));
}

TEST(Checkpoint, RestoreRefusesAnotherTimeStep) {
    const Config config = pour_config();
    Simulation first(settings_of(config));
    first.insert_particles(insertion_settings(config));
    first.step();
    SimulationSettings other = settings_of(config);
    other.time_step *= 0.5;
    Simulation resumed(other);
    try {
        resumed.restore(first.state());
        FAIL() << "expected std::invalid_argument";
    } catch (const std::invalid_argument& error) {
        EXPECT_NE(std::string(error.what()).find("time step"), std::string::npos) << error.what();
    }
    EXPECT_EQ(resumed.size(), 0u);  // refused before anything was taken over
}

// ---- Corrupt files ---------------------------------------------------------------------------

class CorruptCheckpoint : public ::testing::Test {
  protected:
    void SetUp() override {
        const Config config = pour_config();
        Simulation simulation(settings_of(config));
        simulation.insert_particles(insertion_settings(config));
        for (int k = 0; k < 5; ++k) simulation.step();
        bytes_ = io::serialize_checkpoint({to_toml(config), 0.0, simulation.state()});
        path_ = std::filesystem::temp_directory_path() /
                ("cylpack_checkpoint_test_" + std::to_string(::getpid()) + ".bin");
    }

    // Writes the bytes and expects read_checkpoint to refuse them with both phrases.
    void expect_refused(const std::string& bytes, const std::string& phrase) {
        {
            std::ofstream out(path_, std::ios::binary | std::ios::trunc);
            out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        }
        try {
            io::read_checkpoint(path_);
            FAIL() << "expected CheckpointError containing " << phrase;
        } catch (const io::CheckpointError& error) {
            const std::string message = error.what();
            EXPECT_NE(message.find(path_.string()), std::string::npos) << message;
            EXPECT_NE(message.find(phrase), std::string::npos) << message;
        }
    }

    std::string bytes_;
    std::filesystem::path path_;
};

TEST_F(CorruptCheckpoint, IntactFileReadsBack) {
    {
        std::ofstream out(path_, std::ios::binary | std::ios::trunc);
        out.write(bytes_.data(), static_cast<std::streamsize>(bytes_.size()));
    }
    EXPECT_EQ(io::serialize_checkpoint(io::read_checkpoint(path_)), bytes_);
}

TEST_F(CorruptCheckpoint, FlippedByteIsRefused) {
    std::string bytes = bytes_;
    bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x10);
    expect_refused(bytes, "checksum mismatch");
}

TEST_F(CorruptCheckpoint, TruncatedFileIsRefused) {
    expect_refused(bytes_.substr(0, bytes_.size() - 7), "truncated");
    expect_refused(bytes_.substr(0, 20), "truncated header");
}

TEST_F(CorruptCheckpoint, WrongVersionIsRefused) {
    std::string bytes = bytes_;
    bytes[8] = 7;
    expect_refused(bytes, "unsupported checkpoint format version 7");
}

TEST_F(CorruptCheckpoint, WrongMagicIsRefused) {
    std::string bytes = bytes_;
    bytes[0] = 'X';
    expect_refused(bytes, "bad magic");
    expect_refused("", "bad magic");
}

TEST_F(CorruptCheckpoint, MissingFileIsRefused) {
    std::filesystem::remove(path_);
    try {
        io::read_checkpoint(path_);
        FAIL() << "expected CheckpointError";
    } catch (const io::CheckpointError& error) {
        EXPECT_NE(std::string(error.what()).find("cannot open"), std::string::npos);
    }
}

// ---- Through the command ---------------------------------------------------------------------

std::string read_file(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

// Named by process too: ctest runs each test in its own process, possibly several at once.
std::filesystem::path fresh_directory(const std::string& name) {
    const auto directory = std::filesystem::temp_directory_path() /
                           ("cylpack_checkpoint_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(directory);
    return directory;
}

int pour(const std::string& arguments, const std::string& log) {
    const std::string command =
        std::string(CYLPACK_BINARY) + " pour " + arguments + " > " + log + " 2>&1";
    return WEXITSTATUS(std::system(command.c_str()));
}

// 30 particles dropped 0.1 m: contacts from about step 1000 (t ~ 0.09 s); 2400 steps in all,
// stopped at 1400, checkpoints every ~60 steps.
const std::string small_pour =
    "--set particles.count=30 --set box.width_x=0.05 --set box.width_y=0.05 "
    "--set box.height=0.1 --set run.checkpoint_interval=0.005 --set output.frame_interval=0.05 "
    "--threads 2 --seed 5 ";

class PourResume : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        straight_ = new std::filesystem::path(fresh_directory("straight"));
        interrupted_ = new std::filesystem::path(fresh_directory("interrupted"));
        ASSERT_EQ(pour(small_pour + "--set run.max_steps=2400 --out " + straight_->string(),
                       straight_->string() + ".out"),
                  0)
            << read_file(straight_->string() + ".out");
        ASSERT_EQ(pour(small_pour + "--set run.max_steps=1400 --out " + interrupted_->string(),
                       interrupted_->string() + ".out"),
                  0)
            << read_file(interrupted_->string() + ".out");
    }
    static void TearDownTestSuite() {
        std::filesystem::remove_all(*straight_);
        std::filesystem::remove_all(*interrupted_);
        delete straight_;
        delete interrupted_;
    }
    static std::filesystem::path* straight_;
    static std::filesystem::path* interrupted_;
};
std::filesystem::path* PourResume::straight_ = nullptr;
std::filesystem::path* PourResume::interrupted_ = nullptr;

// Every test leaves the interrupted directory as it was (the refusals touch nothing, the resumes
// work on copies), so they pass in any order and in one process.
TEST_F(PourResume, PhysicsKeyCannotBeSetOnResume) {
    const std::string log = interrupted_->string() + ".physics";
    EXPECT_EQ(
        pour("--resume " + interrupted_->string() + " --set material.sliding_friction=0.5", log),
        2);  // a usage error (DESIGN.md: exit status 2)
    EXPECT_NE(read_file(log).find("only run.max_time, run.max_steps"), std::string::npos)
        << read_file(log);
}

TEST_F(PourResume, EditedConfigIsRefusedNamingTheKey) {
    const auto copy = fresh_directory("edited");
    std::filesystem::copy(*interrupted_, copy, std::filesystem::copy_options::recursive);
    std::string config = read_file(copy / "config.toml");
    const std::size_t at = config.find("count = 30");
    ASSERT_NE(at, std::string::npos);
    config.replace(at, 10, "count = 31");
    std::ofstream(copy / "config.toml", std::ios::trunc) << config;
    const std::string log = copy.string() + ".out";
    EXPECT_EQ(pour("--resume " + copy.string(), log), 2);  // an input error
    const std::string text = read_file(log);
    EXPECT_NE(text.find("differs from the config stored in"), std::string::npos) << text;
    EXPECT_NE(text.find("particles.count: 30 in the checkpoint, 31 in config.toml"),
              std::string::npos)
        << text;
}

TEST_F(PourResume, CorruptCheckpointIsRefusedNamingTheFile) {
    const auto copy = fresh_directory("corrupt");
    std::filesystem::copy(*interrupted_, copy, std::filesystem::copy_options::recursive);
    std::string bytes = read_file(copy / "checkpoint.bin");
    bytes[bytes.size() - 100] = static_cast<char>(bytes[bytes.size() - 100] ^ 1);
    std::ofstream(copy / "checkpoint.bin", std::ios::binary | std::ios::trunc) << bytes;
    const std::string log = copy.string() + ".out";
    EXPECT_EQ(pour("--resume " + copy.string() + " --set run.max_steps=2400", log), 2);
    const std::string text = read_file(log);
    EXPECT_NE(text.find((copy / "checkpoint.bin").string()), std::string::npos) << text;
    EXPECT_NE(text.find("checksum mismatch"), std::string::npos) << text;
}

TEST_F(PourResume, ResumedPourWritesTheSamePackingAsTheUninterruptedOne) {
    // A copy, so that the interrupted directory stays at step 1400 for the tests after this one
    // when the whole suite runs in one process (ctest runs each test in a process of its own).
    const auto copy = fresh_directory("resumed");
    std::filesystem::copy(*interrupted_, copy, std::filesystem::copy_options::recursive);
    const std::string log = copy.string() + ".resume";
    ASSERT_EQ(pour("--resume " + copy.string() + " --set run.max_steps=2400", log), 0)
        << read_file(log);
    EXPECT_NE(read_file(log).find("resumed from"), std::string::npos) << read_file(log);
    const std::string packing = read_file(*straight_ / "packing.csv");
    ASSERT_FALSE(packing.empty());
    EXPECT_EQ(packing, read_file(copy / "packing.csv"));
    const std::string contacts = read_file(*straight_ / "contacts.csv");
    EXPECT_GT(std::count(contacts.begin(), contacts.end(), '\n'), 1);  // contacts were carried
    EXPECT_EQ(contacts, read_file(copy / "contacts.csv"));
    // The final checkpoints hold the same state; only output.directory differs in their config.
    const io::Checkpoint a = io::read_checkpoint(*straight_ / "checkpoint.bin");
    const io::Checkpoint b = io::read_checkpoint(copy / "checkpoint.bin");
    EXPECT_EQ(io::serialize_checkpoint({"", 0.0, a.state}),
              io::serialize_checkpoint({"", 0.0, b.state}));
    EXPECT_EQ(a.state.step_count, 2400);
    std::filesystem::remove_all(copy);
}

// --resume on a finished run (its checkpoint is the end state) has nothing to do: it says so,
// exits 0 and leaves summary.json as the run wrote it (it rewrote it with a session of no steps,
// rates 0). The independent truth is the uninterrupted pour's own summary.json, byte for byte.
TEST_F(PourResume, FinishedRunIsLeftAsItIs) {
    const auto copy = fresh_directory("finished");
    std::filesystem::copy(*straight_, copy, std::filesystem::copy_options::recursive);
    const std::string summary = read_file(*straight_ / "summary.json");
    const std::string config = read_file(*straight_ / "config.toml");
    for (const std::string more : {"", " --set run.max_steps=2400 --set run.threads=1"}) {
        const std::string log = copy.string() + ".resume";
        EXPECT_EQ(pour("--resume " + copy.string() + more, log), 0) << read_file(log);
        EXPECT_NE(read_file(log).find("the run in " + copy.string() + " is finished at step 2400"),
                  std::string::npos)
            << read_file(log);
        EXPECT_EQ(read_file(copy / "summary.json"), summary) << more;
        EXPECT_EQ(read_file(copy / "config.toml"), config) << more;
    }
    std::filesystem::remove_all(copy);
}

// The summary of a resumed run counts the wall time of every session (carried in the
// checkpoint), and says where it resumed; the rates are the last session's.
TEST_F(PourResume, ResumedSummaryCountsEverySessionsWallTime) {
    const auto summary_of = [](const std::filesystem::path& run) {
        return nlohmann::json::parse(read_file(run / "summary.json"));
    };
    const nlohmann::json straight = summary_of(*straight_);
    EXPECT_EQ(straight["resumed_at_step"], 0);
    EXPECT_EQ(straight["wall_time"], straight["session_wall_time"]);
    // A copy, like the test above: the interrupted directory stays at step 1400.
    const auto copy = fresh_directory("wall_time");
    std::filesystem::copy(*interrupted_, copy, std::filesystem::copy_options::recursive);
    const std::string log = copy.string() + ".resume";
    ASSERT_EQ(pour("--resume " + copy.string() + " --set run.max_steps=2400", log), 0)
        << read_file(log);
    const nlohmann::json resumed = summary_of(copy);
    ASSERT_EQ(resumed["resumed_at_step"], 1400) << resumed.dump(2);
    EXPECT_TRUE(resumed["wall_time_covers_every_session"].get<bool>());
    const double first_session = io::read_checkpoint(copy / "checkpoint.bin").wall_time -
                                 resumed["session_wall_time"].get<double>();
    EXPECT_GT(first_session, 0.0);
    EXPECT_GT(resumed["wall_time"].get<double>(), resumed["session_wall_time"].get<double>());
    std::filesystem::remove_all(copy);
}

// Versions 1 and 2 (one floor contact per particle) are refused with a message that says why and
// what to do, never half-read: the header of a current file with the old version number.
TEST(Checkpoint, EarlierFormatVersionsAreRefusedClearly) {
    const Config config = pour_config();
    Simulation simulation(settings_of(config));
    simulation.insert_particles(insertion_settings(config));
    for (int k = 0; k < 50; ++k) simulation.step();
    const std::string current =
        io::serialize_checkpoint({to_toml(config), 3.0, simulation.state()});
    for (const std::uint32_t version : {1u, 2u}) {
        std::string old = current;
        std::memcpy(old.data() + 8, &version, sizeof version);
        try {
            io::parse_checkpoint(old, "old.bin");
            ADD_FAILURE() << "version " << version << " was read";
        } catch (const io::CheckpointError& error) {
            const std::string message = error.what();
            EXPECT_NE(message.find("old.bin: checkpoint format version " + std::to_string(version) +
                                   " is from an earlier cylpack"),
                      std::string::npos)
                << message;
            EXPECT_NE(message.find("without --resume"), std::string::npos) << message;
        }
    }
}

}  // namespace
}  // namespace cylpack
