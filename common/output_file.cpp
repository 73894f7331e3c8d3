#include "output_file.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <string>

namespace common {

namespace {

std::string directory_of(const std::string& path) {
    const std::size_t slash = path.find_last_of('/');
    if (slash == std::string::npos) return ".";
    if (slash == 0) return "/";
    return path.substr(0, slash);
}

bool same_file(const struct stat& a, const struct stat& b) { return a.st_dev == b.st_dev && a.st_ino == b.st_ino; }

// Writes all of `bytes` to `fd`, retrying short writes; returns errno on failure, 0 on success.
int write_all(int fd, std::string_view bytes) {
    while (!bytes.empty()) {
        const ssize_t written = ::write(fd, bytes.data(), bytes.size());
        if (written < 0) {
            if (errno == EINTR) continue;
            return errno;
        }
        bytes.remove_prefix(static_cast<std::size_t>(written));
    }
    return 0;
}

}  // namespace

void ignore_file_size_signal() { std::signal(SIGXFSZ, SIG_IGN); }

std::string describe_write_error(int error_number) {
    switch (error_number) {
        case ENOSPC: return "the disk is full (no space left on the device)";
        case EDQUOT: return "the disk quota is exceeded";
        case EFBIG: return "the file is larger than this process may write (ulimit -f)";
        case EIO: return "an input/output error on the device";
        case EROFS: return "the file system is read-only";
        default: return std::strerror(error_number);
    }
}

void check_input_file(const std::string& path, const std::string& what) {
    if (path.empty()) throw BadPath("the " + what + " path is empty");
    struct stat info {};
    if (::stat(path.c_str(), &info) != 0)
        throw BadPath(path + ": cannot read the " + what + " (" + std::strerror(errno) + ")");
    if (S_ISDIR(info.st_mode)) throw BadPath(path + ": the " + what + " is a directory, not a file");
    if (!S_ISREG(info.st_mode))
        throw BadPath(path + ": the " + what + " is not a regular file (a device node, a FIFO or a socket)");
    if (::access(path.c_str(), R_OK) != 0) throw BadPath(path + ": the " + what + " is not readable");
}

void check_output_path(const std::string& path, const std::vector<std::string>& inputs) {
    if (path.empty()) throw BadPath("the output path is empty");
    if (path.back() == '/') throw BadPath(path + ": the output path names a directory, not a file");
    struct stat info {};
    if (::stat(path.c_str(), &info) == 0) {
        if (S_ISDIR(info.st_mode)) throw BadPath(path + ": the output path is a directory");
        if (!S_ISREG(info.st_mode))
            throw BadPath(path + ": the output exists and is not a regular file (a device node, a FIFO or a socket); "
                                 "it is never replaced");
        for (const std::string& input : inputs) {
            struct stat in {};
            if (::stat(input.c_str(), &in) == 0 && same_file(info, in))
                throw BadPath(path + ": the output is the input " + input + "; writing it would destroy the input");
        }
    }
    struct stat link {};
    if (::lstat(path.c_str(), &link) == 0 && S_ISLNK(link.st_mode))
        throw BadPath(path + ": the output is a symbolic link; name the file itself");
    const std::string dir = directory_of(path);
    struct stat dir_info {};
    if (::stat(dir.c_str(), &dir_info) != 0 || !S_ISDIR(dir_info.st_mode))
        throw BadPath(path + ": the output directory " + dir + " does not exist");
    if (::access(dir.c_str(), W_OK) != 0) throw BadPath(path + ": the output directory " + dir + " is not writable");
}

std::string partial_path(const std::string& path) { return path + ".partial"; }

OutputLock::OutputLock(const std::string& path) : lock_path_(path + ".lock") {
    // Retry when the lock file we locked was removed (and perhaps replaced) by its previous holder
    // between our open and our flock: only a lock on the file that bears the name counts.
    for (int attempt = 0; attempt < 100; ++attempt) {
        const int fd = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
        if (fd < 0) throw BadPath(lock_path_ + ": cannot create the lock file (" + std::strerror(errno) + ")");
        if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
            const int error = errno;
            char text[32] = {};
            const ssize_t got = ::pread(fd, text, sizeof text - 1, 0);
            ::close(fd);
            if (error != EWOULDBLOCK) throw BadPath(lock_path_ + ": cannot lock (" + std::strerror(error) + ")");
            std::string holder = got > 0 ? std::string(text, static_cast<std::size_t>(got)) : std::string("?");
            while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
            throw OutputBusy(path + " is being written by process " + holder + " (its lock is " + lock_path_ +
                             "); wait for it to end, or stop it, and run again");
        }
        struct stat held {}, named {};
        if (::fstat(fd, &held) == 0 && ::stat(lock_path_.c_str(), &named) == 0 && same_file(held, named)) {
            const std::string pid = std::to_string(::getpid()) + "\n";
            if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) < 0) {
                // The pid is only for the message of a second writer; the lock holds without it.
            }
            fd_ = fd;
            return;
        }
        ::close(fd);
    }
    throw OutputBusy(lock_path_ + ": the lock file keeps being replaced by other processes");
}

OutputLock::~OutputLock() {
    if (fd_ < 0) return;
    // Remove the name while still holding the lock, so no one can lock the file being removed.
    ::unlink(lock_path_.c_str());
    ::close(fd_);
}

void commit_partial(const std::string& partial, const std::string& path) {
    auto fail = [&](const std::string& step, int error) {
        ::unlink(partial.c_str());
        throw WriteFailed(path + ": cannot " + step + ": " + describe_write_error(error));
    };
    const int fd = ::open(partial.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) fail("reopen " + partial, errno);
    if (::fsync(fd) != 0) {
        const int error = errno;
        ::close(fd);
        fail("sync " + partial + " to disk", error);
    }
    ::close(fd);
    if (::rename(partial.c_str(), path.c_str()) != 0) fail("rename " + partial, errno);
    // Sync the directory too, so the new name survives a crash of the machine.
    const int dir = ::open(directory_of(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dir >= 0) {
        ::fsync(dir);
        ::close(dir);
    }
}

void write_file_atomically(const std::string& path, std::string_view bytes) {
    write_file_atomically(path, std::vector<std::string_view>{bytes});
}

void write_file_atomically(const std::string& path, const std::vector<std::string_view>& pieces) {
    if (path == "-") {
        for (const std::string_view piece : pieces)
            if (std::fwrite(piece.data(), 1, piece.size(), stdout) != piece.size())
                throw WriteFailed("standard output: " + describe_write_error(errno));
        if (std::fflush(stdout) != 0) throw WriteFailed("standard output: " + describe_write_error(errno));
        return;
    }
    const std::string partial = partial_path(path);
    const int fd = ::open(partial.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw WriteFailed(path + ": cannot create " + partial + ": " + describe_write_error(errno));
    int error = 0;
    for (const std::string_view piece : pieces)
        if (error == 0) error = write_all(fd, piece);
    if (::close(fd) != 0 && error == 0) error = errno;
    if (error != 0) {
        ::unlink(partial.c_str());
        throw WriteFailed(path + ": cannot write: " + describe_write_error(error));
    }
    commit_partial(partial, path);
}

}  // namespace common
