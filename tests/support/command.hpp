// Helpers for end-to-end tests that run the cylpack binary and read the files it writes.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace cylpack::testing {

struct CommandResult {
    int status = -1;  // exit status, -1 when the command did not exit normally
    std::string out, err;
};

std::string read_text(const std::filesystem::path& path);
void write_text(const std::filesystem::path& path, const std::string& text);

// Runs `'binary' arguments` through the shell with stdout and stderr captured in
// capture_prefix + ".out" and ".err", which are removed afterwards.
CommandResult run_captured(const std::string& binary, const std::string& arguments,
                           const std::filesystem::path& capture_prefix);

// Starts `binary arguments...` without waiting, stdout and stderr into output; the child's pid,
// or -1 when it cannot be started. The caller waits for it (waitpid). OMP_WAIT_POLICY=passive
// keeps the child's idle OpenMP workers from spinning on shared cores (a 2-thread pour beside a
// busy core otherwise takes ten times as long); it does not change a bit of the results.
pid_t start_in_background(const std::string& binary, const std::vector<std::string>& arguments,
                          const std::filesystem::path& output);

}  // namespace cylpack::testing
