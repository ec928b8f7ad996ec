// Reading contacts.csv back (io/run_reader.hpp): the current form (numeric j, partner, wall) and
// the older one (j = `wall`, neither column) give the same records, and rows whose columns
// disagree are named with file, line and column.
#include "io/run_reader.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "support/command.hpp"

namespace cylpack::io {
namespace {

namespace fs = std::filesystem;
using ::cylpack::testing::write_text;

class ContactsCsv : public ::testing::Test {
  protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        directory_ = fs::temp_directory_path() /
                     ("cylpack_run_reader_test_" + std::to_string(::getpid()) + "_" + info->name());
        fs::remove_all(directory_);
        fs::create_directories(directory_);
    }
    void TearDown() override { fs::remove_all(directory_); }

    // The records of a contacts.csv text, with particles 0..4.
    std::vector<ContactRecord> read(const std::string& text) const {
        write_text(directory_ / "contacts.csv", text);
        return read_contacts_csv(directory_ / "contacts.csv", 5);
    }

    // The message of the RunReadError a text gives, empty when it reads.
    std::string problem(const std::string& text) const {
        try {
            read(text);
        } catch (const RunReadError& error) {
            return error.what();
        }
        return "";
    }

    fs::path directory_;
};

constexpr const char* current_header =
    "i,j,partner,scenario,overlap,nx,ny,nz,px,py,pz,fn,ftx,fty,ftz,wall\n";

// Three rows by hand, a pair, a floor contact and another pair, in both forms.
constexpr const char* current_form =
    "i,j,partner,scenario,overlap,nx,ny,nz,px,py,pz,fn,ftx,fty,ftz,wall\n"
    "0,3,particle,face-face,1e-6,0,0,1,0.01,0.02,0.03,2.5,0.1,0,0,\n"
    "2,-1,wall,edge-plane,2e-6,0,0,-1,0.04,0.05,0,7,0,0.2,0,floor\n"
    "1,4,particle,band-edge,3e-6,1,0,0,0.06,0.07,0.08,0.5,0,0,0.3,\n";
constexpr const char* older_form =
    "i,j,scenario,overlap,nx,ny,nz,px,py,pz,fn,ftx,fty,ftz\n"
    "0,3,face-face,1e-6,0,0,1,0.01,0.02,0.03,2.5,0.1,0,0\n"
    "2,wall,edge-plane,2e-6,0,0,-1,0.04,0.05,0,7,0,0.2,0\n"
    "1,4,band-edge,3e-6,1,0,0,0.06,0.07,0.08,0.5,0,0,0.3\n";

void expect_the_three_rows(const std::vector<ContactRecord>& contacts) {
    ASSERT_EQ(contacts.size(), 3u);
    EXPECT_EQ(contacts[0].i, 0);
    EXPECT_EQ(contacts[0].j, 3);
    EXPECT_EQ(contacts[0].scenario, Scenario::face_face);
    EXPECT_EQ(contacts[0].overlap, 1e-6);
    EXPECT_EQ(contacts[0].normal_force, 2.5);
    EXPECT_EQ(contacts[0].tangential_force.x, 0.1);
    EXPECT_EQ(contacts[1].i, 2);
    EXPECT_EQ(contacts[1].j, wall_id);
    EXPECT_EQ(contacts[1].scenario, Scenario::edge_plane);
    EXPECT_EQ(contacts[1].normal.z, -1.0);
    EXPECT_EQ(contacts[1].point.x, 0.04);
    EXPECT_EQ(contacts[1].normal_force, 7.0);
    EXPECT_EQ(contacts[1].tangential_force.y, 0.2);
    EXPECT_EQ(contacts[2].i, 1);
    EXPECT_EQ(contacts[2].j, 4);
    EXPECT_EQ(contacts[2].scenario, Scenario::band_edge);
    EXPECT_EQ(contacts[2].normal.x, 1.0);
    EXPECT_EQ(contacts[2].point.z, 0.08);
    EXPECT_EQ(contacts[2].tangential_force.z, 0.3);
}

TEST_F(ContactsCsv, CurrentFormReads) {
    expect_the_three_rows(read(current_form));
}

TEST_F(ContactsCsv, OlderFormStillReads) {
    expect_the_three_rows(read(older_form));
}

// The columns are found by name, so their order is free, and spaces around fields are allowed.
TEST_F(ContactsCsv, ColumnsInAnotherOrderRead) {
    expect_the_three_rows(
        read("wall,partner,i,j,scenario,overlap,nx,ny,nz,px,py,pz,fn,ftx,fty,ftz\n"
             ",particle,0,3,face-face,1e-6,0,0,1,0.01,0.02,0.03,2.5,0.1,0,0\n"
             " floor , wall ,2, -1 ,edge-plane,2e-6,0,0,-1,0.04,0.05,0,7,0,0.2,0\n"
             ",particle,1,4,band-edge,3e-6,1,0,0,0.06,0.07,0.08,0.5,0,0,0.3\n"));
}

// Every wall DESIGN.md names reads as a wall; the analysis does not tell them apart.
TEST_F(ContactsCsv, EveryContractWallNameReads) {
    for (const char* name : {"floor", "x0", "x1", "y0", "y1", "tube", "mesh:0", "mesh:1234"}) {
        const auto contacts = read(std::string(current_header) +
                                   "2,-1,wall,face-plane,0,0,0,-1,0,0,0,1,0,0,0," + name + "\n");
        ASSERT_EQ(contacts.size(), 1u) << name;
        EXPECT_EQ(contacts[0].j, wall_id) << name;
    }
}

TEST_F(ContactsCsv, PartnerAtOddsWithJIsNamed) {
    const std::string text = std::string(current_header) +
                             "0,-1,particle,face-plane,0,0,0,-1,0,0,0,1,0,0,0,floor\n"
                             "0,3,wall,face-face,0,0,0,1,0,0,0,1,0,0,0,\n"
                             "0,3,neighbour,face-face,0,0,0,1,0,0,0,1,0,0,0,\n";
    const std::string message = problem(text);
    EXPECT_NE(
        message.find("contacts.csv:2:3: column 'partner': \"particle\" but j = \"-1\" is a wall"),
        std::string::npos)
        << message;
    EXPECT_NE(
        message.find("contacts.csv:3:3: column 'partner': \"wall\" but j = \"3\" is a particle"),
        std::string::npos)
        << message;
    EXPECT_NE(message.find("contacts.csv:4:3: column 'partner': \"neighbour\" is neither"),
              std::string::npos)
        << message;
}

TEST_F(ContactsCsv, WallNameAtOddsWithJIsNamed) {
    const std::string text = std::string(current_header) +
                             "0,-1,wall,face-plane,0,0,0,-1,0,0,0,1,0,0,0,ceiling\n"
                             "0,-1,wall,face-plane,0,0,0,-1,0,0,0,1,0,0,0,\n"
                             "0,-1,wall,face-plane,0,0,0,-1,0,0,0,1,0,0,0,mesh:\n"
                             "0,3,particle,face-face,0,0,0,1,0,0,0,1,0,0,0,floor\n";
    const std::string message = problem(text);
    EXPECT_NE(message.find("contacts.csv:2:16: column 'wall': \"ceiling\" names no wall"),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("contacts.csv:3:16: column 'wall': \"\" names no wall"),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("contacts.csv:4:16: column 'wall': \"mesh:\" names no wall"),
              std::string::npos)
        << message;
    EXPECT_NE(
        message.find("contacts.csv:5:16: column 'wall': \"floor\" in a particle-particle row"),
        std::string::npos)
        << message;
}

// -1 is the wall and nothing else: -2 is an id out of range, in either form.
TEST_F(ContactsCsv, NegativeIdsOtherThanTheWallAreOutOfRange) {
    const std::string message = problem(std::string(older_form) +
                                        "0,-2,face-face,0,0,0,1,0,0,0,1,0,0,0\n"
                                        "-1,2,face-face,0,0,0,1,0,0,0,1,0,0,0\n");
    EXPECT_NE(message.find("contacts.csv:5:2: column 'j': particle id -2 out of range"),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("contacts.csv:6:1: column 'i': particle id -1 out of range"),
              std::string::npos)
        << message;
}

TEST_F(ContactsCsv, DuplicatedOptionalColumnIsNamed) {
    const std::string message =
        problem("i,j,partner,scenario,overlap,nx,ny,nz,px,py,pz,fn,ftx,fty,ftz,partner\n");
    EXPECT_NE(message.find("contacts.csv:1:16: duplicate header field 'partner'"),
              std::string::npos)
        << message;
}

}  // namespace
}  // namespace cylpack::io
