// End-to-end test of the cylpack command line itself: the exit status of every command is 0, 1 or
// 2 (DESIGN.md: 0 success, 1 a run that failed, 2 a usage or input error), never one of CLI11's
// own codes (105 to 114), and a word that is not a command is named as such.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "support/command.hpp"

namespace {

namespace fs = std::filesystem;
using cylpack::testing::CommandResult;

CommandResult cylpack_command(const std::string& arguments) {
    return cylpack::testing::run_captured(CYLPACK_BINARY, arguments,
                                          fs::temp_directory_path() / "cylpack_cli_test");
}

// The commands that `cylpack --help` lists, as DESIGN.md and the README name them.
const std::vector<std::string> commands = {"contact", "config", "pour",  "exclvol",
                                           "analyze", "report", "sweep", "export"};

// Usage errors that CLI11 itself detects, each of which exited with CLI11's own code (an option
// that is not one: 109 ExtrasError; an option without its value: 106 ArgumentMismatch; a value
// that is not a number: 105 ConversionError; a required option missing: 106 RequiredError).
TEST(CommandLine, UsageErrorsExitWithTwo) {
    const std::vector<std::string> usage_errors = {
        "pour --no-such-option",
        "pour --threads",
        "pour --threads abc",
        "pour --seed 1.5",
        "analyze --threads abc",
        "report --threads -3",
        "sweep --jobs abc",
        "contact --frobnicate",
        "config --set",
        "exclvol",
        "export",
        "--no-such-option",
        "",
    };
    for (const std::string& arguments : usage_errors) {
        const CommandResult r = cylpack_command(arguments);
        EXPECT_EQ(r.status, 2) << "cylpack " << arguments << "\n" << r.out << r.err;
        EXPECT_FALSE(r.err.empty()) << "cylpack " << arguments << ": no message";
    }
}

TEST(CommandLine, HelpAndVersionExitWithZero) {
    for (const std::string arguments : {"--help", "--version", "pour --help", "sweep --help"}) {
        const CommandResult r = cylpack_command(arguments);
        EXPECT_EQ(r.status, 0) << "cylpack " << arguments << "\n" << r.out << r.err;
    }
}

// `cylpack --help` states the three codes of DESIGN.md.
TEST(CommandLine, HelpListsTheExitCodes) {
    const CommandResult r = cylpack_command("--help");
    ASSERT_EQ(r.status, 0) << r.err;
    for (const std::string code : {"0 success", "1 a run that failed", "2 a usage or input error"})
        EXPECT_NE(r.out.find(code), std::string::npos) << code << "\n" << r.out;
}

// A word that is no command: named, with the list of commands (CLI11 said only "A subcommand is
// required"), exit 2.
TEST(CommandLine, UnknownCommandIsNamedAndTheCommandsListed) {
    const CommandResult r = cylpack_command("frobnicate --out x");
    EXPECT_EQ(r.status, 2) << r.out << r.err;
    EXPECT_NE(r.err.find("'frobnicate' is not a command"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("A subcommand is required"), std::string::npos) << r.err;
    for (const std::string& command : commands)
        EXPECT_NE(r.err.find(command), std::string::npos) << command << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
}

// No command at all: CLI11's message, then the commands, exit 2.
TEST(CommandLine, MissingCommandListsTheCommands) {
    const CommandResult r = cylpack_command("");
    EXPECT_EQ(r.status, 2) << r.out << r.err;
    for (const std::string& command : commands)
        EXPECT_NE(r.err.find(command), std::string::npos) << command << "\n" << r.err;
}

// An input error found by the command itself (a case file that does not exist) is 2 as well,
// and a run that cannot read its run directory is too: `analyze` of a directory with no run.
TEST(CommandLine, InputErrorsExitWithTwo) {
    const fs::path missing = fs::temp_directory_path() / "cylpack_cli_test_no_such_file.toml";
    fs::remove(missing);
    EXPECT_EQ(cylpack_command("config " + missing.string()).status, 2);
    const fs::path empty = fs::temp_directory_path() / "cylpack_cli_test_empty_run";
    fs::remove_all(empty);
    fs::create_directories(empty);
    EXPECT_EQ(cylpack_command("analyze " + empty.string()).status, 2);
    fs::remove_all(empty);
}

}  // namespace
