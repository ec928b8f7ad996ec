// The atomic file writer (atomic_file.hpp).
#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace cylpack::io {

AtomicFile::AtomicFile(std::filesystem::path path, std::string_view suffix)
    : path_(std::move(path)), temporary_(path_.string() + std::string(suffix)) {
    fd_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd_ < 0) fail("cannot create", errno);
}

AtomicFile::~AtomicFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!committed_) ::unlink(temporary_.c_str());
}

void AtomicFile::fail(const std::string& what, int error_number) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    ::unlink(temporary_.c_str());
    throw std::runtime_error(what + " " + temporary_.string() + ": " + std::strerror(error_number));
}

void AtomicFile::write(std::string_view bytes) {
    if (fd_ < 0) throw std::logic_error("AtomicFile::write after commit or a failed write");
    std::size_t written = 0;
    while (written < bytes.size()) {
        const ssize_t n = ::write(fd_, bytes.data() + written, bytes.size() - written);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) fail("cannot write", n < 0 ? errno : ENOSPC);
        written += static_cast<std::size_t>(n);
    }
}

void AtomicFile::commit(bool durable) {
    if (fd_ < 0) throw std::logic_error("AtomicFile::commit after commit or a failed write");
    if (durable && ::fsync(fd_) != 0) fail("cannot fsync", errno);
    // close() reports what a delayed write could not store (NFS, some full file systems).
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) fail("cannot write", errno);
    std::error_code error;
    std::filesystem::rename(temporary_, path_, error);
    if (error) {
        ::unlink(temporary_.c_str());
        throw std::runtime_error("cannot rename " + temporary_.string() + " to " + path_.string() +
                                 ": " + error.message());
    }
    committed_ = true;
    if (durable) {
        // The rename itself is durable only once the directory is synced.
        const std::filesystem::path parent = path_.has_parent_path() ? path_.parent_path() : ".";
        const int directory = ::open(parent.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
        if (directory >= 0) {
            ::fsync(directory);
            ::close(directory);
        }
    }
}

void write_file_atomic(const std::filesystem::path& path, std::string_view text) {
    AtomicFile file(path);
    file.write(text);
    file.commit();
}

}  // namespace cylpack::io
