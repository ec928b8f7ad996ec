// The one way cylpack writes a file that must be whole or absent: under a temporary name beside
// it, renamed into place once complete.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace cylpack::io {

// A file written to path + suffix (".tmp" unless given) and renamed to path by commit(), so that
// path holds either the whole new file or what it held before. A write that fails (a full disk:
// ENOSPC) throws std::runtime_error naming the temporary file and the reason, and removes it;
// so does an AtomicFile destroyed without commit() (an error elsewhere, an exception).
class AtomicFile {
  public:
    explicit AtomicFile(std::filesystem::path path, std::string_view suffix = ".tmp");
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    void write(std::string_view bytes);
    // durable: the file is fsync'ed before the rename and its directory after it, so that the
    // file survives a crash of the machine (checkpoints).
    void commit(bool durable = false);

    const std::filesystem::path& path() const { return path_; }
    const std::filesystem::path& temporary() const { return temporary_; }

  private:
    [[noreturn]] void fail(const std::string& what, int error_number);

    std::filesystem::path path_, temporary_;
    int fd_ = -1;
    bool committed_ = false;
};

// text as the whole of path, through an AtomicFile.
void write_file_atomic(const std::filesystem::path& path, std::string_view text);

}  // namespace cylpack::io
