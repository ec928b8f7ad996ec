// End-to-end tests of `cylpack analyze` through the built binary on a hand-built run directory.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/analyze_run.hpp"
#include "io/config.hpp"
#include "io/csv.hpp"
#include "support/command.hpp"

namespace {

namespace fs = std::filesystem;
using cylpack::io::format_number;

using ::cylpack::testing::CommandResult;
using ::cylpack::testing::read_text;
using ::cylpack::testing::write_text;

// The lattice: 4 x 4 vertical columns of 12 aligned flat disks (L/D = 0.5, d_p = 10 mm), the
// columns one diameter apart (bands touching across the periodic box of width 4 D), the disks of
// a column s = L - 1 um apart (faces overlapping by 1 um, so that they stack by the paper's
// strict axial bound), the bottom layer on the floor. Contacts: every face-face pair of a column
// (fn = 2.8 N), every band-band-parallel pair of a layer (fn = 0.1 N) and every bottom disk with
// the floor (face-plane, 10 N); no tangential forces.
constexpr int columns_per_side = 4;
constexpr int layers = 12;
constexpr double face_overlap = 1e-6;
constexpr double face_force = 2.8;
constexpr double band_force = 0.1;
constexpr double wall_force = 10.0;

struct Lattice {
    cylpack::Config config;
    double radius = 0.0, length = 0.0, spacing = 0.0, width = 0.0;
    int count() const { return columns_per_side * columns_per_side * layers; }
    int id(int cx, int cy, int k) const {
        return (k * columns_per_side + cy) * columns_per_side + cx;
    }
    double x(int c) const { return (c + 0.5) * 2.0 * radius; }
    double z(int k) const { return 0.5 * length + k * spacing; }
};

Lattice make_lattice() {
    Lattice l;
    l.config.particles.aspect_ratio = 0.5;
    l.config.particles.equivalent_diameter = 0.01;
    l.config.particles.count = l.count();
    const cylpack::Cylinder shape = cylpack::particle_shape(l.config.particles);
    l.radius = shape.radius;
    l.length = shape.length;
    l.spacing = l.length - face_overlap;
    l.width = columns_per_side * 2.0 * l.radius;
    l.config.box.width_x = l.width;
    l.config.box.width_y = l.width;
    return l;
}

std::string row(const std::vector<double>& values) {
    std::string text;
    for (double v : values) {
        // Appended piecewise: "," + std::string&& trips GCC 12's false -Wrestrict (PR 105329).
        if (!text.empty()) text += ',';
        text += format_number(v);
    }
    return text + "\n";
}

std::string packing_text(const Lattice& l) {
    std::string text = "id,x,y,z,qw,qx,qy,qz,R,L,vx,vy,vz,wx,wy,wz\n";
    for (int k = 0; k < layers; ++k) {
        for (int cy = 0; cy < columns_per_side; ++cy) {
            for (int cx = 0; cx < columns_per_side; ++cx) {
                text += std::to_string(l.id(cx, cy, k)) + "," +
                        row({l.x(cx), l.x(cy), l.z(k), 1, 0, 0, 0, l.radius, l.length, 0, 0, 0, 0,
                             0, 0});
            }
        }
    }
    return text;
}

std::string contact_row(int i, const std::string& j, const std::string& scenario,
                        const std::vector<double>& numbers) {
    return std::to_string(i) + "," + j + "," + scenario + "," + row(numbers);
}

std::string contacts_text(const Lattice& l) {
    std::string text = "i,j,scenario,overlap,nx,ny,nz,px,py,pz,fn,ftx,fty,ftz\n";
    const double d = 2.0 * l.radius;
    for (int k = 0; k < layers; ++k) {
        for (int cy = 0; cy < columns_per_side; ++cy) {
            for (int cx = 0; cx < columns_per_side; ++cx) {
                const int i = l.id(cx, cy, k);
                if (k + 1 < layers) {
                    text += contact_row(i, std::to_string(l.id(cx, cy, k + 1)), "face-face",
                                        {face_overlap, 0, 0, 1, l.x(cx), l.x(cy),
                                         l.z(k) + 0.5 * l.spacing, face_force, 0, 0, 0});
                }
                const int east = l.id((cx + 1) % columns_per_side, cy, k);
                const int north = l.id(cx, (cy + 1) % columns_per_side, k);
                text += contact_row(
                    std::min(i, east), std::to_string(std::max(i, east)), "band-band-parallel",
                    {0, 1, 0, 0, l.x(cx) + 0.5 * d, l.x(cy), l.z(k), band_force, 0, 0, 0});
                text += contact_row(
                    std::min(i, north), std::to_string(std::max(i, north)), "band-band-parallel",
                    {0, 0, 1, 0, l.x(cx), l.x(cy) + 0.5 * d, l.z(k), band_force, 0, 0, 0});
                if (k == 0) {
                    text += contact_row(i, "wall", "face-plane",
                                        {0, 0, 0, -1, l.x(cx), l.x(cy), 0, wall_force, 0, 0, 0});
                }
            }
        }
    }
    return text;
}

// Solid fraction of the lattice between lo and hi, by hand: vertical disks, so each one adds
// pi R^2 times the length of its [z - L/2, z + L/2] inside [lo, hi].
double lattice_density(const Lattice& l, double lo, double hi) {
    double solid = 0.0;
    for (int k = 0; k < layers; ++k) {
        const double inside =
            std::min(hi, l.z(k) + 0.5 * l.length) - std::max(lo, l.z(k) - 0.5 * l.length);
        solid += columns_per_side * columns_per_side * std::numbers::pi * l.radius * l.radius *
                 std::max(0.0, inside);
    }
    return solid / (l.width * l.width * (hi - lo));
}

class AnalyzeCommand : public ::testing::Test {
  protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() /
               ("cylpack_analyze_test_" + std::to_string(::getpid()) + "_" + info->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
        lattice_ = make_lattice();
        write_text(dir_ / "config.toml", cylpack::to_toml(lattice_.config));
        write_text(dir_ / "packing.csv", packing_text(lattice_));
        write_text(dir_ / "contacts.csv", contacts_text(lattice_));
    }
    void TearDown() override {
        if (!HasFailure()) fs::remove_all(dir_);
    }

    CommandResult cylpack(const std::string& arguments) const {
        return ::cylpack::testing::run_captured(CYLPACK_BINARY, arguments,
                                                dir_.parent_path() / dir_.filename());
    }

    CommandResult analyze(const std::string& extra = "") const {
        return cylpack("analyze '" + dir_.string() + "'" + extra);
    }

    nlohmann::json analysis() const {
        return nlohmann::json::parse(read_text(dir_ / "analysis.json"));
    }

    fs::path dir_;
    Lattice lattice_;
};

TEST_F(AnalyzeCommand, LatticeGivesTheHandKnownNumbers) {
    const CommandResult run = analyze();
    ASSERT_EQ(run.status, 0) << run.err;
    EXPECT_NE(run.out.find("packing density"), std::string::npos) << run.out;
    const nlohmann::json j = analysis();
    const Lattice& l = lattice_;
    const double d_p = 0.01;

    // Slab: 2 d_p to H_max - 2 d_p with H_max the top of the highest disk minus d_p.
    const double bed_top = l.z(layers - 1) + 0.5 * l.length;
    const double lo = 2.0 * d_p, hi = bed_top - d_p - 2.0 * d_p;
    EXPECT_NEAR(j["packing"]["bed_top_m"].get<double>(), bed_top, 1e-12);
    EXPECT_NEAR(j["packing"]["H_max_m"].get<double>(), bed_top - d_p, 1e-12);
    EXPECT_NEAR(j["packing"]["slab_bottom_m"].get<double>(), lo, 1e-12);
    EXPECT_NEAR(j["packing"]["slab_top_m"].get<double>(), hi, 1e-12);
    // About pi/4 (bands touching in a square array), less the 1 um face overlaps counted twice.
    const double density = lattice_density(l, lo, hi);
    EXPECT_NEAR(density, std::numbers::pi / 4.0, 2e-3 * std::numbers::pi / 4.0);
    EXPECT_NEAR(j["packing"]["packing_density"].get<double>(), density, 1e-12);
    EXPECT_NEAR(j["packing"]["porosity"].get<double>(), 1.0 - density, 1e-12);
    // Layers 3..7 reach into [0.02, 0.0456) m; centres of layers 3..6 lie in it.
    EXPECT_EQ(j["packing"]["particles_in_slab"].get<int>(), 5 * 16);
    EXPECT_NEAR(j["sphericity"]["sphericity"].get<double>(),
                cylpack::sphericity(cylpack::particle_shape(l.config.particles)), 1e-12);
    // Eq. 7b corrected at L/D = 0.5: 2 (0.5) + 3 + pi + (pi/2) / 0.5.
    EXPECT_NEAR(j["excluded_volume_ratio"]["cylinder_7b_corrected"].get<double>(),
                1.0 + 3.0 + std::numbers::pi + std::numbers::pi, 1e-12);

    // Every slab disk (layers 3..6) has 4 band and 2 face neighbours.
    EXPECT_EQ(j["coordination"]["particle_count"].get<int>(), 64);
    EXPECT_DOUBLE_EQ(j["coordination"]["mean"].get<double>(), 6.0);
    EXPECT_DOUBLE_EQ(j["coordination"]["standard_deviation"].get<double>(), 0.0);
    EXPECT_EQ(j["coordination"]["count_by_coordination"][6].get<int>(), 64);

    // Contact points in the slab: face-face between layers 3|4 .. 6|7 (4 per column, 64), and
    // band-band in layers 3..6 (32 per layer, 128).
    EXPECT_EQ(j["scenarios"]["total_contacts"].get<int>(), 192);
    EXPECT_NEAR(j["scenarios"]["face-face"].get<double>(), 1.0 / 3.0, 1e-12);
    EXPECT_NEAR(j["scenarios"]["band-band"].get<double>(), 2.0 / 3.0, 1e-12);
    EXPECT_NEAR(j["scenarios"]["band-band-parallel"].get<double>(), 2.0 / 3.0, 1e-12);
    EXPECT_DOUBLE_EQ(j["scenarios"]["face-edge"].get<double>(), 0.0);

    // Flat-lying disks: chi = 1 in the oblate form, in the slab and in the bottom layer.
    for (const char* region : {"slab", "bottom_layer"}) {
        const auto& o = j["orientation"][region];
        EXPECT_EQ(o["chi_form"].get<std::string>(), "oblate") << region;
        EXPECT_NEAR(o["chi"].get<double>(), 1.0, 1e-12) << region;
        EXPECT_NEAR(o["chi_oblate"].get<double>(), 1.0, 1e-12) << region;
    }
    EXPECT_EQ(j["orientation"]["slab"]["particle_count"].get<int>(), 64);
    EXPECT_EQ(j["orientation"]["bottom_layer"]["particle_count"].get<int>(), 16);

    // The 16 columns are the stacks at every delta_cr, each of 12 disks.
    ASSERT_EQ(j["stacks"].size(), 3u);
    for (const auto& s : j["stacks"]) {
        EXPECT_EQ(s["stack_count"].get<int>(), 16);
        EXPECT_EQ(s["largest_stack"].get<int>(), layers);
        EXPECT_EQ(s["particles_in_stacks"].get<int>(), l.count());
    }

    // Slab forces: (64 x 2.8 + 128 x 0.1) / 192 = 1 N; the face contacts above 2 <f>, the band
    // ones below 0.2 <f>. Whole bed: 176 face and 384 band contacts.
    EXPECT_EQ(j["forces"]["contact_count"].get<int>(), 192);
    EXPECT_NEAR(j["forces"]["mean_force_N"].get<double>(), 1.0, 1e-12);
    EXPECT_NEAR(j["forces"]["fraction_above_2_mean"].get<double>(), 1.0 / 3.0, 1e-12);
    EXPECT_NEAR(j["forces"]["fraction_below_0.2_mean"].get<double>(), 2.0 / 3.0, 1e-12);
    EXPECT_NEAR(j["forces"]["bed"]["mean_force_N"].get<double>(),
                (176 * face_force + 384 * band_force) / 560.0, 1e-12);
    EXPECT_EQ(j["run"]["wall_contact_count"].get<int>(), 16);

    const std::vector<std::pair<std::string, std::string>> curves{
        {"density_profile.csv", "z_m,density"},
        {"rdf.csv", "r_over_min_dl,g,pairs"},
        {"rdf_local.csv", "r_over_min_dl,g,pairs"},
        {"theta_z_hist.csv", "theta_deg_low,theta_deg_high,count,fraction"},
        {"theta_z_hist_bottom.csv", "theta_deg_low,theta_deg_high,count,fraction"},
        {"coordination_hist.csv", "cn,count,fraction"},
        {"scenario_fractions.csv", "scenario,count,fraction,part_of"},
        {"stack_sizes.csv", "delta_cr_over_r,size,count"},
        {"force_pdf_linear.csv",
         "f_over_mean_low,f_over_mean_high,f_over_mean_centre,count,fraction,probability_density"},
        {"force_pdf_log.csv",
         "f_over_mean_low,f_over_mean_high,f_over_mean_centre,count,fraction,probability_density"},
        {"force_profile.csv", "z_low_m,z_high_m,z_centre_m,contact_count,mean_force_N"}};
    for (const auto& [name, header] : curves) {
        ASSERT_TRUE(fs::exists(dir_ / name)) << name;
        const cylpack::io::CsvTable table = cylpack::io::read_csv_file(dir_ / name);
        std::string got;
        for (const auto& f : table.header.fields) got += (got.empty() ? "" : ",") + f;
        EXPECT_EQ(got, header) << name;
        EXPECT_FALSE(table.rows.empty()) << name;
    }
    // stack_sizes.csv: one row per delta_cr, 16 stacks of 12.
    const auto stacks = cylpack::io::read_csv_file(dir_ / "stack_sizes.csv");
    ASSERT_EQ(stacks.rows.size(), 3u);
    EXPECT_EQ(stacks.rows[1].fields[0], "0.1");
    EXPECT_EQ(stacks.rows[1].fields[1], "12");
    EXPECT_EQ(stacks.rows[1].fields[2], "16");
    // The RDF reaches half the box width at most (5 units of L would be beyond it).
    EXPECT_LE(j["rdf"]["r_max_over_min_dl"].get<double>() * l.length, 0.5 * l.width + 1e-12);
}

// The RDF holds the peak at the longer dimension: D = 6.67 L for L/D = 0.15 and L = 5.5 D for 5.5
// lie beyond the default 5 units of min(D, L), so the reach grows to the longer one + 1.
TEST(RdfReach, CoversTheLongerDimension) {
    EXPECT_EQ(cylpack::analysis::rdf_reach_units(5.0, 1.0, 1.0), 5.0);
    EXPECT_EQ(cylpack::analysis::rdf_reach_units(5.0, 1.0, 0.25), 5.0);
    EXPECT_DOUBLE_EQ(cylpack::analysis::rdf_reach_units(5.0, 1.0, 0.15), 1.0 / 0.15 + 1.0);
    EXPECT_DOUBLE_EQ(cylpack::analysis::rdf_reach_units(5.0, 1.0, 5.5), 6.5);
    EXPECT_EQ(cylpack::analysis::rdf_reach_units(9.0, 1.0, 5.5), 9.0);
}

TEST_F(AnalyzeCommand, SlabBoundsFromTheCommandLine) {
    const CommandResult run = analyze(" --slab-bottom 0.03 --slab-top 0.04");
    ASSERT_EQ(run.status, 0) << run.err;
    const nlohmann::json j = analysis();
    EXPECT_DOUBLE_EQ(j["packing"]["slab_bottom_m"].get<double>(), 0.03);
    EXPECT_DOUBLE_EQ(j["packing"]["slab_top_m"].get<double>(), 0.04);
    EXPECT_NEAR(j["packing"]["packing_density"].get<double>(),
                lattice_density(lattice_, 0.03, 0.04), 1e-12);
}

TEST_F(AnalyzeCommand, MissingPackingIsAnError) {
    fs::remove(dir_ / "packing.csv");
    const CommandResult run = analyze();
    EXPECT_EQ(run.status, 2);
    EXPECT_NE(run.err.find((dir_ / "packing.csv").string() + ": file not found"), std::string::npos)
        << run.err;
    EXPECT_FALSE(fs::exists(dir_ / "analysis.json"));
}

// A disk that fills up while the analysis is written, simulated without root: its files go
// through "<name>.tmp", and rdf.csv.tmp is made a symbolic link to /dev/full beforehand, where
// every write fails with ENOSPC, after density_profile.csv has been written. An analysis from
// before is there too. Exit 1 (the command failed, its input did not), the file and the reason
// named, and none of either analysis left (no analysis.json, no curve, no .tmp).
TEST_F(AnalyzeCommand, DiskFullLeavesNoPartialAnalysis) {
    ASSERT_EQ(analyze().status, 0);
    ASSERT_TRUE(fs::exists(dir_ / "analysis.json"));
    fs::create_symlink("/dev/full", dir_ / "rdf.csv.tmp");
    const CommandResult run = analyze();
    EXPECT_EQ(run.status, 1) << run.err;
    EXPECT_NE(run.err.find("cannot write " + (dir_ / "rdf.csv.tmp").string() +
                           ": No space left on device"),
              std::string::npos)
        << run.err;
    for (const auto& entry : fs::directory_iterator(dir_)) {
        const std::string name = entry.path().filename().string();
        EXPECT_TRUE(name == "config.toml" || name == "packing.csv" || name == "contacts.csv")
            << name;
    }
}

TEST_F(AnalyzeCommand, MalformedNumberNamesLineAndColumn) {
    // Particle 3 is on line 5; y is column 3.
    std::string text = packing_text(lattice_);
    std::istringstream lines(text);
    std::string line, edited;
    for (int n = 1; std::getline(lines, line); ++n) {
        if (n == 5) {
            const auto first = line.find(',');
            const auto second = line.find(',', first + 1);
            const auto third = line.find(',', second + 1);
            line = line.substr(0, second + 1) + "1.2.3" + line.substr(third);
        }
        edited += line + "\n";
    }
    write_text(dir_ / "packing.csv", edited);
    const CommandResult run = analyze();
    EXPECT_EQ(run.status, 2);
    EXPECT_NE(run.err.find("packing.csv:5:3: column 'y': malformed number \"1.2.3\""),
              std::string::npos)
        << run.err;
    EXPECT_FALSE(fs::exists(dir_ / "analysis.json"));
}

TEST_F(AnalyzeCommand, BadContactsAreNamed) {
    std::string text = "i,j,scenario,overlap,nx,ny,nz,px,py,pz,fn,ftx,fty,ftz\n";
    text += "0,1,face-fase,0,0,0,1,0,0,0,1,0,0,0\n";
    text += "0,999,face-face,0,0,0,1,0,0,0,1,0,0,0\n";
    write_text(dir_ / "contacts.csv", text);
    const CommandResult run = analyze();
    EXPECT_EQ(run.status, 2);
    EXPECT_NE(
        run.err.find("contacts.csv:2:3: column 'scenario': unknown scenario label \"face-fase\""),
        std::string::npos)
        << run.err;
    EXPECT_NE(run.err.find("contacts.csv:3:2: column 'j': particle id 999 out of range"),
              std::string::npos)
        << run.err;
}

// A contacts.csv cut at a row boundary reads without a syntax error; summary.json's counts show
// it. The independent truth is the lattice's contacts counted by construction: 11 face-face
// pairs in each of the 16 columns, 2 band pairs per disk of each of the 12 layers, and the 16
// bottom disks on the floor; without the last layer's 32 band rows, 528 pairs are left.
TEST_F(AnalyzeCommand, ContactsCutAtARowBoundaryAreRefused) {
    const int columns = columns_per_side * columns_per_side;
    const int pairs = columns * (layers - 1) + 2 * columns * layers;
    ASSERT_EQ(pairs, 560);
    write_text(dir_ / "summary.json",
               "{\"settle_reason\": \"settled\", \"steps\": 1, "
               "\"pair_contacts\": 560, \"wall_contacts\": 16}\n");
    const CommandResult whole = analyze();
    ASSERT_EQ(whole.status, 0) << whole.err;

    const std::string text = contacts_text(lattice_);
    std::size_t end = text.size() - 1;  // before the last newline
    for (int rows = 0; rows < 2 * columns; ++rows) end = text.rfind('\n', end - 1);
    write_text(dir_ / "contacts.csv", text.substr(0, end + 1));
    fs::remove(dir_ / "analysis.json");
    const CommandResult cut = analyze();
    EXPECT_EQ(cut.status, 2);
    EXPECT_NE(cut.err.find((dir_ / "contacts.csv").string() +
                           ": expected 560 particle-particle and 16 wall rows (pair_contacts and "
                           "wall_contacts of " +
                           (dir_ / "summary.json").string() + "), found 528 and 16"),
              std::string::npos)
        << cut.err;
    EXPECT_FALSE(fs::exists(dir_ / "analysis.json"));
}

TEST_F(AnalyzeCommand, BadHeaderIsNamed) {
    write_text(dir_ / "contacts.csv", "i,j,overlap\n0,1,0\n");
    const CommandResult run = analyze();
    EXPECT_EQ(run.status, 2);
    EXPECT_NE(run.err.find("contacts.csv:1: bad header: missing fields scenario"),
              std::string::npos)
        << run.err;
}

// The per-particle file, the |theta_z| histograms and the excluded-volume curves, against what
// the lattice is by construction and against the Kihara form of the isotropic excluded volume.
TEST_F(AnalyzeCommand, PerParticleFileAndCurvesHoldTheHandKnownValues) {
    const CommandResult run = analyze();
    ASSERT_EQ(run.status, 0) << run.err;
    const Lattice& l = lattice_;
    const nlohmann::json j = analysis();
    // m g = rho (pi d_p^3 / 4) g with the default density 2500 kg/m^3 and g = 9.81 m/s^2.
    EXPECT_NEAR(j["run"]["particle_weight_N"].get<double>(),
                2500.0 * std::numbers::pi * 1e-6 / 4.0 * 9.81, 1e-15);

    const cylpack::io::CsvTable particles =
        cylpack::io::read_csv_file(dir_ / "particle_measures.csv");
    std::vector<std::string> header = particles.header.fields;
    ASSERT_EQ(header.size(), 16u);
    EXPECT_EQ(header[9], "theta_z_deg");
    EXPECT_EQ(header[14], "stack_0.1");
    ASSERT_EQ(particles.rows.size(), static_cast<std::size_t>(l.count()));
    for (int k = 0; k < layers; ++k) {
        for (int cy = 0; cy < columns_per_side; ++cy) {
            for (int cx = 0; cx < columns_per_side; ++cx) {
                const int id = l.id(cx, cy, k);
                const auto& f = particles.rows[static_cast<std::size_t>(id)].fields;
                ASSERT_EQ(f[0], std::to_string(id));
                EXPECT_NEAR(std::stod(f[3]), l.z(k), 1e-15);
                EXPECT_DOUBLE_EQ(std::stod(f[6]), 1.0);  // axis along z: q = identity
                EXPECT_DOUBLE_EQ(std::stod(f[9]), 90.0);
                // 4 band neighbours in the layer, a face neighbour above and below.
                EXPECT_EQ(f[10], std::to_string(4 + (k > 0) + (k + 1 < layers))) << id;
                EXPECT_EQ(f[11], (k >= 3 && k <= 6) ? "1" : "0") << id;  // centre in the slab
                EXPECT_EQ(f[12], k == 0 ? "1" : "0") << id;
                // Stacks are the columns, numbered by their smallest member: the layer-0 disk.
                for (std::size_t c = 13; c < 16; ++c)
                    EXPECT_EQ(f[c], std::to_string(l.id(cx, cy, 0))) << id;
            }
        }
    }

    const auto abs_theta = cylpack::io::read_csv_file(dir_ / "abs_theta_z_hist.csv");
    ASSERT_EQ(abs_theta.rows.size(), 18u);  // 5 degree bins on [0, 90]
    EXPECT_EQ(abs_theta.rows.back().fields[2], "64");
    EXPECT_EQ(abs_theta.rows.front().fields[2], "0");
    const auto abs_bottom = cylpack::io::read_csv_file(dir_ / "abs_theta_z_hist_bottom.csv");
    EXPECT_EQ(abs_bottom.rows.back().fields[2], "16");
    EXPECT_DOUBLE_EQ(std::stod(abs_bottom.rows.back().fields[4]), 1.0 / 5.0);  // per degree

    // Isotropic V_ex / V_p of a convex body, 2 + 2 A R_mean / V (Kihara): for a cylinder of
    // D = 1, L = x (R_mean = x/4 + pi/8) that is 2x + 3 + pi + pi/(2x); for a sphere (the
    // spheroid at L/D = 1) 8. Sphericity of the L = D cylinder: (2/3) 1.5^(2/3).
    const auto curves = cylpack::io::read_csv_file(dir_ / "excluded_volume_curves.csv");
    ASSERT_EQ(curves.rows.size(), 61u);
    bool saw_one = false;
    for (const auto& r : curves.rows) {
        const double x = std::stod(r.fields[0]);
        EXPECT_NEAR(std::stod(r.fields[2]),
                    2 * x + 3 + std::numbers::pi + std::numbers::pi / (2 * x), 1e-9 * (1 + 1 / x));
        EXPECT_EQ(r.fields[5].empty(), x < 1.0) << x;
        if (std::abs(x - 1.0) < 1e-12) {
            saw_one = true;
            EXPECT_NEAR(std::stod(r.fields[1]), 8.0, 1e-9);
            EXPECT_NEAR(std::stod(r.fields[6]), 2.0 / 3.0 * std::cbrt(1.5 * 1.5), 1e-12);
        }
    }
    EXPECT_TRUE(saw_one);
    EXPECT_NEAR(std::stod(curves.rows.front().fields[0]), 0.1, 1e-15);
    EXPECT_NEAR(std::stod(curves.rows.back().fields[0]), 10.0, 1e-12);
}

// --threads sets the analysis's OpenMP team, which analysis.json and the summary state, and the
// numbers do not depend on it (integer counts and per-pair flags, summed in a fixed order): every
// file but analysis.json's timing block is byte-identical between 1 and 2 threads.
TEST_F(AnalyzeCommand, ThreadCountIsStatedAndChangesNoNumber) {
    std::map<int, std::map<std::string, std::string>> files;
    std::map<int, nlohmann::json> analyses;
    for (int threads : {1, 2}) {
        const CommandResult run = analyze(" --threads " + std::to_string(threads));
        ASSERT_EQ(run.status, 0) << run.err;
        EXPECT_NE(run.out.find(" s, " + std::to_string(threads) +
                               (threads == 1 ? " thread\n" : " threads\n")),
                  std::string::npos)
            << run.out;
        nlohmann::json j = analysis();
        EXPECT_EQ(j["timing"]["threads"].get<int>(), threads);
        j.erase("timing");
        analyses[threads] = j;
        for (const auto& entry : fs::directory_iterator(dir_))
            if (entry.path().extension() == ".csv")
                files[threads][entry.path().filename().string()] = read_text(entry.path());
    }
    EXPECT_EQ(analyses[1], analyses[2]);
    EXPECT_GT(files[1].size(), 10u);
    EXPECT_EQ(files[1], files[2]);
    EXPECT_NE(analyze(" --threads -1").status, 0);
}

}  // namespace
