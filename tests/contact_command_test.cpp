// End-to-end tests of `cylpack contact` through the built binary: the CSV contract and its errors.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "io/csv.hpp"
#include "support/command.hpp"

namespace {

namespace fs = std::filesystem;

const std::string input_header = "id,xi,yi,zi,qwi,qxi,qyi,qzi,Ri,Li,xj,yj,zj,qwj,qxj,qyj,qzj,Rj,Lj";
const std::string output_header = "id,contact,overlap,nx,ny,nz,px,py,pz,scenario";

// Two coaxial cylinders R = 5 mm, L = 10 mm, j stacked on i with centres 9.9 mm apart: the faces
// overlap axially by 0.1 mm, so contact 1, overlap 1e-4 m, normal +z (i to j), point midway
// between i's top face (z = 5 mm) and j's bottom face (z = 4.9 mm), scenario face-face.
const std::string stacked_row = "stack,0,0,0,1,0,0,0,0.005,0.01,0,0,0.0099,1,0,0,0,0.005,0.01";
// The same pair 0.2 mm apart.
const std::string separated_row = "gap,0,0,0,1,0,0,0,0.005,0.01,0,0,0.0102,1,0,0,0,0.005,0.01";

using ::cylpack::testing::CommandResult;
using ::cylpack::testing::read_text;
using ::cylpack::testing::write_text;

class ContactCommand : public ::testing::Test {
  protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() /
               ("cylpack_contact_test_" + std::to_string(::getpid()) + "_" + info->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override {
        if (!HasFailure()) fs::remove_all(dir_);
    }

    fs::path path(const std::string& name) const { return dir_ / name; }

    // Runs `cylpack <arguments>` with stdout and stderr captured beside the test directory.
    CommandResult cylpack(const std::string& arguments) const {
        return ::cylpack::testing::run_captured(CYLPACK_BINARY, arguments,
                                                dir_.parent_path() / dir_.filename());
    }

    // Writes `input` to in.csv and runs the command on it, output to out.csv.
    CommandResult contact(const std::string& input) const {
        write_text(path("in.csv"), input);
        return cylpack("contact --input '" + path("in.csv").string() + "' --output '" +
                       path("out.csv").string() + "'");
    }

    // The command must fail with status 2, say each of `needles` on stderr, and leave no output
    // file (nor a temporary one) behind.
    void expect_refused(const std::string& input, const std::vector<std::string>& needles) const {
        const CommandResult run = contact(input);
        EXPECT_EQ(run.status, 2) << run.err;
        for (const auto& needle : needles) {
            EXPECT_NE(run.err.find(needle), std::string::npos)
                << "stderr lacks [" << needle << "]:\n"
                << run.err;
        }
        EXPECT_FALSE(fs::exists(path("out.csv")));
        for (const auto& entry : fs::directory_iterator(dir_)) {
            EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos)
                << entry.path();
        }
    }

    fs::path dir_;
};

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

std::vector<std::string> fields_of(const std::string& line) {
    return cylpack::io::parse_csv(output_header + "\n" + line + "\n").rows.at(0).fields;
}

double number(const std::string& text) {
    std::size_t used = 0;
    const double value = std::stod(text, &used);
    EXPECT_EQ(used, text.size()) << text;
    return value;
}

TEST_F(ContactCommand, StackedCoaxialPairIsFaceFaceWithTheAxialOverlap) {
    const CommandResult run =
        contact(input_header + "\n" + stacked_row + "\n" + separated_row + "\n");
    ASSERT_EQ(run.status, 0) << run.err;
    const auto lines = lines_of(read_text(path("out.csv")));
    ASSERT_EQ(lines.size(), 3u);
    EXPECT_EQ(lines[0], output_header);
    const auto f = fields_of(lines[1]);
    ASSERT_EQ(f.size(), 10u);
    EXPECT_EQ(f[0], "stack");
    EXPECT_EQ(f[1], "1");
    EXPECT_NEAR(number(f[2]), 1e-4, 1e-12);
    EXPECT_NEAR(number(f[3]), 0.0, 1e-12);
    EXPECT_NEAR(number(f[4]), 0.0, 1e-12);
    EXPECT_NEAR(number(f[5]), 1.0, 1e-12);
    EXPECT_NEAR(number(f[6]), 0.0, 1e-12);
    EXPECT_NEAR(number(f[7]), 0.0, 1e-12);
    EXPECT_NEAR(number(f[8]), 0.00495, 1e-12);
    EXPECT_EQ(f[9], "face-face");
    EXPECT_EQ(lines[2], "gap,0,0,0,0,0,0,0,0,none");
}

TEST_F(ContactCommand, SwappingTheBodiesFlipsTheNormal) {
    const std::string swapped = "swap,0,0,0.0099,1,0,0,0,0.005,0.01,0,0,0,1,0,0,0,0.005,0.01";
    const CommandResult run = contact(input_header + "\n" + swapped + "\n");
    ASSERT_EQ(run.status, 0) << run.err;
    const auto f = fields_of(lines_of(read_text(path("out.csv"))).at(1));
    EXPECT_EQ(f[1], "1");
    EXPECT_NEAR(number(f[2]), 1e-4, 1e-12);
    EXPECT_NEAR(number(f[5]), -1.0, 1e-12);
    EXPECT_NEAR(number(f[8]), 0.00495, 1e-12);
    EXPECT_EQ(f[9], "face-face");
}

TEST_F(ContactCommand, ExampleFileGivesOneRowPerPairWithTheScenarioItIsNamedFor) {
    const fs::path example = fs::path(CYLPACK_SOURCE_DIR) / "examples" / "pairs.csv";
    const CommandResult run = cylpack("contact --input '" + example.string() + "' --output -");
    ASSERT_EQ(run.status, 0) << run.err;
    const auto input = cylpack::io::parse_csv(read_text(example));
    const auto lines = lines_of(run.out);
    ASSERT_EQ(lines.size(), input.rows.size() + 1);
    EXPECT_EQ(lines[0], output_header);
    for (std::size_t k = 0; k < input.rows.size(); ++k) {
        const auto f = fields_of(lines[k + 1]);
        const std::string& id = input.rows[k].fields[0];
        EXPECT_EQ(f[0], id);
        EXPECT_EQ(f[9], id == "separated" ? "none" : id) << lines[k + 1];
        EXPECT_EQ(f[1], id == "separated" ? "0" : "1");
        for (std::size_t c = 2; c <= 8; ++c) EXPECT_TRUE(std::isfinite(number(f[c])));
    }
}

TEST_F(ContactCommand, ReorderedAndExtraColumnsGiveTheSameResult) {
    ASSERT_EQ(contact(input_header + "\n" + stacked_row + "\n").status, 0);
    const std::string reference = read_text(path("out.csv"));
    fs::remove(path("out.csv"));
    // Reversed order, an extra column in front and one at the end, spaces around names.
    const std::string header =
        "note, Lj ,Rj,qzj,qyj,qxj,qwj,zj,yj,xj,Li,Ri,qzi,qyi,qxi,qwi,zi,yi,xi,id,colour";
    const std::string row =
        "\"free, text\",0.01,0.005,0,0,0,1,0.0099,0,0,0.01,0.005,0,0,0,1,0,0,"
        "0,stack,red";
    const CommandResult run = contact(header + "\n" + row + "\n");
    ASSERT_EQ(run.status, 0) << run.err;
    EXPECT_EQ(read_text(path("out.csv")), reference);
}

TEST_F(ContactCommand, CrlfQuotesAndBlankLinesAreAccepted) {
    const std::string row = "\"a,b\",0,0,0,1,0,0,0,0.005,0.01,0,0,0.0099,1,0,0,0,0.005,\"0.01\"";
    const CommandResult run = contact(input_header + "\r\n" + row + "\r\n\r\n\r\n");
    ASSERT_EQ(run.status, 0) << run.err;
    const auto lines = lines_of(read_text(path("out.csv")));
    ASSERT_EQ(lines.size(), 2u);
    EXPECT_EQ(lines[1].substr(0, 8), "\"a,b\",1,");
}

TEST_F(ContactCommand, HeaderOnlyGivesHeaderOnly) {
    const CommandResult run = contact(input_header + "\n");
    ASSERT_EQ(run.status, 0) << run.err;
    EXPECT_EQ(read_text(path("out.csv")), output_header + "\n");
}

TEST_F(ContactCommand, OutputDashWritesStandardOutput) {
    write_text(path("in.csv"), input_header + "\n" + separated_row + "\n");
    const CommandResult run =
        cylpack("contact --input '" + path("in.csv").string() + "' --output -");
    ASSERT_EQ(run.status, 0) << run.err;
    EXPECT_EQ(run.out, output_header + "\ngap,0,0,0,0,0,0,0,0,none\n");
    EXPECT_TRUE(run.err.empty()) << run.err;
}

TEST_F(ContactCommand, QuaternionWithinOneMillionthIsNormalised) {
    // |q| = 1 + 5e-7: accepted, and normalised to the identity, so the result is unchanged.
    const std::string row = "stack,0,0,0,1.0000005,0,0,0,0.005,0.01,0,0,0.0099,1,0,0,0,0.005,0.01";
    ASSERT_EQ(contact(input_header + "\n" + stacked_row + "\n").status, 0);
    const std::string reference = lines_of(read_text(path("out.csv"))).at(1);
    fs::remove(path("out.csv"));
    const CommandResult run = contact(input_header + "\n" + row + "\n");
    ASSERT_EQ(run.status, 0) << run.err;
    EXPECT_EQ(lines_of(read_text(path("out.csv"))).at(1), reference);
}

TEST_F(ContactCommand, QuaternionBeyondOneMillionthIsRefused) {
    const std::string row = "stack,0,0,0,1,0,0,0,0.005,0.01,0,0,0.0099,1.000002,0,0,0,0.005,0.01";
    expect_refused(input_header + "\n" + stacked_row + "\n" + row + "\n",
                   {"in.csv:3:", "qwj,qxj,qyj,qzj", "differs from 1 by 2e-06"});
    expect_refused(
        input_header + "\n" + "z,0,0,0,0,0,0,0,0.005,0.01,0,0,0.0099,1,0,0,0,0.005,0.01\n",
        {"in.csv:2:", "qwi,qxi,qyi,qzi", "length 0"});
}

TEST_F(ContactCommand, MissingHeaderFieldsAreListed) {
    expect_refused("id,xi,yi,zi,qxi,qyi,qzi,Ri,Li,xj,yj,zj,qwj,qxj,qyj,qzj,Rj\n",
                   {"in.csv:1:", "missing header fields: qwi, Lj"});
}

TEST_F(ContactCommand, DuplicateHeaderFieldsAreRefused) {
    expect_refused(input_header + ",xi\n" + stacked_row + ",0\n",
                   {"in.csv:1:", "duplicate header field 'xi'", "columns 2, 20"});
}

TEST_F(ContactCommand, RowsWithTooFewOrTooManyFieldsAreRefused) {
    expect_refused(input_header + "\n" + stacked_row + "\n" + "short,0,0\n",
                   {"in.csv:3:", "too few fields: 3 where the header has 19"});
    expect_refused(input_header + "\n" + stacked_row + ",7\n", {"in.csv:2:", "too many fields"});
}

TEST_F(ContactCommand, MalformedNumbersNameLineColumnAndText) {
    const std::string bad = "b,0,0,0,1,0,0,0,0.005,0.01,0,0,0.0099,1,0,0,0,5e-3x,0.01";
    expect_refused(input_header + "\n" + stacked_row + "\n" + bad + "\n",
                   {"in.csv:3:", "column 'Rj'", "malformed number \"5e-3x\""});
    const std::string empty = "e,0,,0,1,0,0,0,0.005,0.01,0,0,0.0099,1,0,0,0,0.005,0.01";
    expect_refused(input_header + "\n" + empty + "\n", {"in.csv:2:", "column 'yi'", "empty"});
}

TEST_F(ContactCommand, NonFiniteNumbersAreRefused) {
    const std::string row = "n,nan,0,0,1,0,0,0,0.005,0.01,0,0,inf,1,0,0,0,0.005,1e999";
    expect_refused(input_header + "\n" + row + "\n",
                   {"in.csv:2: column 'xi': non-finite number \"nan\"",
                    "in.csv:2: column 'zj': non-finite number \"inf\"", "in.csv:2: column 'Lj'",
                    "out of the range"});
}

TEST_F(ContactCommand, RadiusAndLengthMustBePositive) {
    const std::string row = "r,0,0,0,1,0,0,0,0,0.01,0,0,0.0099,1,0,0,0,0.005,-0.01";
    expect_refused(input_header + "\n" + row + "\n",
                   {"in.csv:2: column 'Ri': radius must be positive",
                    "in.csv:2: column 'Lj': length must be positive, got \"-0.01\""});
}

TEST_F(ContactCommand, EmptyFileIsRefused) {
    expect_refused("", {"in.csv", "empty file"});
    expect_refused("\n\r\n\n", {"in.csv", "empty file"});
}

TEST_F(ContactCommand, MissingInputFileIsRefused) {
    const CommandResult run = cylpack("contact --input '" + path("absent.csv").string() +
                                      "' --output '" + path("out.csv").string() + "'");
    EXPECT_EQ(run.status, 2);
    EXPECT_NE(run.err.find("absent.csv"), std::string::npos) << run.err;
    EXPECT_NE(run.err.find("No such file"), std::string::npos) << run.err;
    EXPECT_FALSE(fs::exists(path("out.csv")));
}

TEST_F(ContactCommand, UnwritableOutputIsRefused) {
    write_text(path("in.csv"), input_header + "\n" + stacked_row + "\n");
    const fs::path nowhere = path("no_such_dir") / "out.csv";
    CommandResult run = cylpack("contact --input '" + path("in.csv").string() + "' --output '" +
                                nowhere.string() + "'");
    EXPECT_EQ(run.status, 2);
    EXPECT_NE(run.err.find("cannot write output file"), std::string::npos) << run.err;
    EXPECT_NE(run.err.find(nowhere.string()), std::string::npos) << run.err;
    // A directory in the way: the temporary file is made, the rename fails and it is removed.
    fs::create_directories(path("taken"));
    run = cylpack("contact --input '" + path("in.csv").string() + "' --output '" +
                  path("taken").string() + "'");
    EXPECT_EQ(run.status, 2);
    EXPECT_NE(run.err.find("cannot write output file"), std::string::npos) << run.err;
    for (const auto& entry : fs::directory_iterator(dir_)) {
        EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos);
    }
}

TEST_F(ContactCommand, FailedRunLeavesAnExistingOutputUntouched) {
    write_text(path("out.csv"), "previous results\n");
    write_text(path("in.csv"), input_header + "\n" + stacked_row + "\n" + "bad,row\n");
    const CommandResult run = cylpack("contact --input '" + path("in.csv").string() +
                                      "' --output '" + path("out.csv").string() + "'");
    EXPECT_EQ(run.status, 2);
    EXPECT_EQ(read_text(path("out.csv")), "previous results\n");
}

// --output naming the input file, by the same path, another spelling of it, a symlink or a hard
// link, is refused with exit status 2 and the input left as it was (the results replaced it). The
// independent truth is the input's bytes, read back; a distinct output is still written.
TEST_F(ContactCommand, OutputThatIsTheInputIsRefused) {
    const std::string input = input_header + "\n" + stacked_row + "\n";
    write_text(path("in.csv"), input);
    fs::create_directories(path("sub"));
    fs::create_symlink(path("in.csv"), path("link.csv"));
    fs::create_hard_link(path("in.csv"), path("hard.csv"));
    for (const fs::path& output :
         {path("in.csv"), path("sub") / ".." / "in.csv", path("link.csv"), path("hard.csv")}) {
        const CommandResult run =
            cylpack("contact -i '" + path("in.csv").string() + "' -o '" + output.string() + "'");
        EXPECT_EQ(run.status, 2) << output;
        EXPECT_NE(run.err.find("the output file '" + output.string() + "' is the input file '" +
                               path("in.csv").string() + "'"),
                  std::string::npos)
            << run.err;
        EXPECT_EQ(read_text(path("in.csv")), input) << output;
        EXPECT_TRUE(fs::is_symlink(path("link.csv")));
    }
    const CommandResult other = cylpack("contact -i '" + path("link.csv").string() + "' -o '" +
                                        path("out.csv").string() + "'");
    EXPECT_EQ(other.status, 0) << other.err;
    EXPECT_EQ(read_text(path("in.csv")), input);
}

TEST_F(ContactCommand, EveryBadRowIsReportedNotJustTheFirst) {
    const std::string bad1 = "a,x,0,0,1,0,0,0,0.005,0.01,0,0,0.0099,1,0,0,0,0.005,0.01";
    const std::string bad2 = "b,0,0,0,1,0,0,0,0.005,0.01,0,0,0.0099,1,0,0,0,0.005,0";
    expect_refused(input_header + "\n" + bad1 + "\n" + stacked_row + "\n" + bad2 + "\n",
                   {"in.csv:2: column 'xi'", "in.csv:4: column 'Lj'"});
}

TEST_F(ContactCommand, HelpExplainsTheContract) {
    const CommandResult run = cylpack("contact --help");
    EXPECT_EQ(run.status, 0);
    for (const char* needle :
         {"--input", "--output", "id,contact,overlap,nx,ny,nz,px,py,pz,scenario", "qwi,qxi,qyi,qzi",
          "SI units", "from i towards j", "1e-6", "face-face", "none", "periodic"}) {
        EXPECT_NE(run.out.find(needle), std::string::npos) << needle;
    }
}

// --flat-smoothing: the energy-consistent contact. For the coaxial stack the two domes' tops meet
// on the axis: D = delta + 2 R tan(eps / 2) with eps = kappa D / (2R), and the force factor is
// 1 / (1 - kappa / (1 + cos eps)) (two domes, each growing at kappa / (2 (1 + cos eps)) per unit
// of D; docs/contact_point.md), solved here by iteration.
TEST_F(ContactCommand, FlatSmoothingGivesTheDomesFixedPointAndItsForceFactor) {
    write_text(path("in.csv"), input_header + "\n" + stacked_row + "\n" + separated_row + "\n");
    const CommandResult run =
        cylpack("contact --input '" + path("in.csv").string() + "' --output - --flat-smoothing 1");
    ASSERT_EQ(run.status, 0) << run.err;
    const auto lines = lines_of(run.out);
    ASSERT_EQ(lines.size(), 3u);
    EXPECT_EQ(lines[0], output_header + ",force_factor");
    const auto f = cylpack::io::parse_csv(lines[0] + "\n" + lines[1] + "\n").rows.at(0).fields;
    ASSERT_EQ(f.size(), 11u);
    const double radius = 0.005, delta = 1e-4;
    double depth = delta;
    for (int k = 0; k < 100; ++k)
        depth = delta + 2.0 * radius * std::tan(0.5 * depth / (2.0 * radius));
    const double eps = depth / (2.0 * radius);
    EXPECT_NEAR(number(f[2]), depth, 1e-12);
    EXPECT_NEAR(number(f[5]), 1.0, 1e-12);
    EXPECT_NEAR(number(f[8]), 0.00495, 1e-12);
    EXPECT_EQ(f[9], "face-face");
    EXPECT_NEAR(number(f[10]), 1.0 / (1.0 - 1.0 / (1.0 + std::cos(eps))), 1e-9);
    EXPECT_EQ(lines[2], "gap,0,0,0,0,0,0,0,0,none,1");
}

// Every usage error exits with 2 (DESIGN.md), whichever option CLI11 refuses.
TEST_F(ContactCommand, UsageErrorsExitWithTwo) {
    write_text(path("in.csv"), input_header + "\n" + stacked_row + "\n");
    const CommandResult range =
        cylpack("contact --input '" + path("in.csv").string() + "' --output - --flat-smoothing 2");
    EXPECT_EQ(range.status, 2);
    EXPECT_NE(range.err.find("--flat-smoothing"), std::string::npos) << range.err;
    EXPECT_EQ(cylpack("contact --output -").status, 2);
    EXPECT_EQ(cylpack("pour --threads many").status, 2);
    EXPECT_EQ(cylpack("contact --help").status, 0);
}

// The command reads its input row by row. Its output must stay what it was when it held the
// whole file: tests/regression/contact_pairs_result*.csv are the results of the 400 pairs of
// contact_pairs.csv (every scenario, quoted ids) from the binary of bcba05d, which parsed the
// whole file first; both read through a file and through standard input.
TEST_F(ContactCommand, StreamedOutputIsByteIdenticalToTheWholeFileOne) {
    const fs::path data = fs::path(CYLPACK_SOURCE_DIR) / "tests" / "regression";
    const std::string input = (data / "contact_pairs.csv").string();
    for (const bool smoothed : {false, true}) {
        const std::string expected = read_text(
            data / (smoothed ? "contact_pairs_result_smoothed.csv" : "contact_pairs_result.csv"));
        ASSERT_FALSE(expected.empty());
        const std::string option = smoothed ? " --flat-smoothing 1" : "";
        const CommandResult run = cylpack("contact --input '" + input + "' --output '" +
                                          path("out.csv").string() + "'" + option);
        ASSERT_EQ(run.status, 0) << run.err;
        EXPECT_EQ(read_text(path("out.csv")), expected) << smoothed;
        const CommandResult piped =
            cylpack("contact --input - --output -" + option + " < '" + input + "'");
        ASSERT_EQ(piped.status, 0) << piped.err;
        EXPECT_EQ(piped.out, expected) << smoothed;
    }
}

// Streaming: the memory of the command does not grow with its input. 300,000 rows (20 MB of text;
// held whole, as the binary of bcba05d did, they took a peak of 410 MB) pass through a pipe, and
// the child's peak resident memory (getrusage) stays below the size of the text itself.
TEST_F(ContactCommand, MemoryDoesNotGrowWithTheInput) {
    const std::size_t rows = 300000;
    {
        std::ofstream in(path("big.csv"), std::ios::binary);
        in << input_header << '\n';
        for (std::size_t k = 0; k < rows; ++k)
            in << "pair_" << k << (k % 2 ? stacked_row.substr(5) : separated_row.substr(3)) << '\n';
    }
    const auto input_bytes = fs::file_size(path("big.csv"));
    const CommandResult run = cylpack("contact --input - --output '" + path("out.csv").string() +
                                      "' < '" + path("big.csv").string() + "'");
    ASSERT_EQ(run.status, 0) << run.err;
    rusage usage{};
    ASSERT_EQ(getrusage(RUSAGE_CHILDREN, &usage), 0);
    const double peak_bytes = 1024.0 * static_cast<double>(usage.ru_maxrss);  // ru_maxrss: KiB
    EXPECT_LT(peak_bytes, static_cast<double>(input_bytes))
        << "peak " << peak_bytes << " bytes for " << input_bytes << " bytes of input";
    // Every row answered, in order.
    const auto lines = lines_of(read_text(path("out.csv")));
    ASSERT_EQ(lines.size(), rows + 1);
    EXPECT_EQ(lines[1], "pair_0,0,0,0,0,0,0,0,0,none");
    EXPECT_EQ(lines[2].substr(0, 9), "pair_1,1,");
}

}  // namespace
