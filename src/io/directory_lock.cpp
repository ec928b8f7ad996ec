// The flock(2) lock of a run or sweep directory (directory_lock.hpp).
#include "io/directory_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

namespace cylpack::io {

std::optional<DirectoryLock> DirectoryLock::try_acquire(const std::filesystem::path& directory,
                                                        std::string_view file_name) {
    std::filesystem::path path = directory / file_name;
    const int descriptor = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (descriptor < 0)
        throw std::runtime_error("cannot open the lock file " + path.string() + ": " +
                                 std::strerror(errno));
    while (::flock(descriptor, LOCK_EX | LOCK_NB) != 0) {
        if (errno == EINTR) continue;
        const int error = errno;
        ::close(descriptor);
        if (error == EWOULDBLOCK) return std::nullopt;
        throw std::runtime_error("cannot lock " + path.string() + ": " + std::strerror(error));
    }
    return DirectoryLock(descriptor, std::move(path));
}

DirectoryLock::DirectoryLock(DirectoryLock&& other) noexcept
    : descriptor_(std::exchange(other.descriptor_, -1)), path_(std::move(other.path_)) {}

DirectoryLock& DirectoryLock::operator=(DirectoryLock&& other) noexcept {
    if (this != &other) {
        if (descriptor_ >= 0) ::close(descriptor_);
        descriptor_ = std::exchange(other.descriptor_, -1);
        path_ = std::move(other.path_);
    }
    return *this;
}

DirectoryLock::~DirectoryLock() {
    if (descriptor_ >= 0) ::close(descriptor_);
}

}  // namespace cylpack::io
