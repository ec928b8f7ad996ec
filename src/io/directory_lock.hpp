// An exclusive lock on a directory for one process at a time: flock(2) on a lock file inside it.
#pragma once

#include <filesystem>
#include <optional>
#include <string_view>
#include <utility>

namespace cylpack::io {

// The lock file of a run directory (`cylpack pour`) and of a sweep directory (`cylpack sweep`).
inline constexpr std::string_view run_lock_file_name = "run.lock";
inline constexpr std::string_view sweep_lock_file_name = "sweep.lock";

// Holds an exclusive flock(2) on directory/file_name while it lives. The kernel drops the lock
// when the descriptor closes, so it is released when the process ends, by a crash or a kill as
// well; the descriptor is close-on-exec, so that no child process (a sweep's pours, the report's
// python) keeps it after this process has gone. The file itself stays: it is empty, and
// removing it would let a second process lock a new file while a third still holds the old one.
class DirectoryLock {
  public:
    // Takes the lock without waiting, creating the file if need be. Nothing when another
    // process holds it; throws std::runtime_error naming the file when it cannot be opened.
    static std::optional<DirectoryLock> try_acquire(const std::filesystem::path& directory,
                                                    std::string_view file_name);

    DirectoryLock(DirectoryLock&& other) noexcept;
    DirectoryLock& operator=(DirectoryLock&& other) noexcept;
    DirectoryLock(const DirectoryLock&) = delete;
    DirectoryLock& operator=(const DirectoryLock&) = delete;
    ~DirectoryLock();

    const std::filesystem::path& path() const { return path_; }

  private:
    DirectoryLock(int descriptor, std::filesystem::path path)
        : descriptor_(descriptor), path_(std::move(path)) {}
    int descriptor_ = -1;
    std::filesystem::path path_;
};

}  // namespace cylpack::io
