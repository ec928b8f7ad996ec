// Tests of io::AtomicFile, the one writer of files that must be whole or absent: what the file
// system holds after a commit, after an AtomicFile dropped without one, and after a write that
// fails on a full disk (a temporary name made a symbolic link to /dev/full, where every write
// fails with ENOSPC).
#include "io/atomic_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>

#include "support/command.hpp"

namespace {

namespace fs = std::filesystem;
using cylpack::io::AtomicFile;
using cylpack::testing::read_text;
using cylpack::testing::write_text;

fs::path fresh_directory(const std::string& name) {
    const fs::path directory =
        fs::temp_directory_path() /
        ("cylpack_atomic_file_test_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(directory);
    fs::create_directories(directory);
    return directory;
}

std::size_t entries(const fs::path& directory) {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& entry : fs::directory_iterator(directory)) ++n;
    return n;
}

TEST(AtomicFile, CommitPutsTheWholeFileUnderItsNameAndNothingElse) {
    const fs::path directory = fresh_directory("commit");
    const fs::path path = directory / "out.csv";
    write_text(path, "the earlier file\n");
    for (const bool durable : {false, true}) {
        AtomicFile file(path);
        EXPECT_EQ(file.temporary(), directory / "out.csv.tmp");
        file.write("a,b\n");
        file.write("1,2\n");
        // Until the commit the final name keeps what it held.
        EXPECT_EQ(read_text(path), durable ? "a,b\n1,2\n" : "the earlier file\n");
        file.commit(durable);
        EXPECT_EQ(read_text(path), "a,b\n1,2\n");
        EXPECT_EQ(entries(directory), 1u);
    }
    fs::remove_all(directory);
}

TEST(AtomicFile, DroppedWithoutCommitLeavesTheEarlierFileAndNoTemporary) {
    const fs::path directory = fresh_directory("dropped");
    const fs::path path = directory / "out.csv";
    write_text(path, "the earlier file\n");
    {
        AtomicFile file(path, ".tmp.42");
        EXPECT_EQ(file.temporary(), directory / "out.csv.tmp.42");
        file.write("half of a new one");
        EXPECT_TRUE(fs::exists(file.temporary()));
    }
    EXPECT_EQ(read_text(path), "the earlier file\n");
    EXPECT_EQ(entries(directory), 1u);
    fs::remove_all(directory);
}

TEST(AtomicFile, AFullDiskThrowsNamingTheFileAndLeavesNoTemporary) {
    const fs::path directory = fresh_directory("full");
    const fs::path path = directory / "checkpoint.bin";
    write_text(path, "the last good state");
    fs::create_symlink("/dev/full", directory / "checkpoint.bin.tmp");
    try {
        AtomicFile file(path);
        file.write(std::string(1 << 16, 'x'));
        file.commit(true);
        ADD_FAILURE() << "no error on a full disk";
    } catch (const std::runtime_error& e) {
        EXPECT_EQ(std::string(e.what()), "cannot write " +
                                             (directory / "checkpoint.bin.tmp").string() +
                                             ": No space left on device");
    }
    EXPECT_FALSE(fs::exists(fs::symlink_status(directory / "checkpoint.bin.tmp")));
    EXPECT_EQ(read_text(path), "the last good state");
    fs::remove_all(directory);
}

TEST(AtomicFile, AMissingDirectoryIsNamed) {
    const fs::path path = fs::temp_directory_path() / "cylpack_no_such_directory" / "out.csv";
    try {
        AtomicFile file(path);
        ADD_FAILURE() << "no error for a missing directory";
    } catch (const std::runtime_error& e) {
        EXPECT_EQ(std::string(e.what()),
                  "cannot create " + path.string() + ".tmp: No such file or directory");
    }
}

}  // namespace
