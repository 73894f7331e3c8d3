// Output files a user can trust, shared by edsim, edstat and edpreset: a path is checked before any
// work is spent on it, a second writer of the same output is refused while the first lives, and a
// file appears under its final name only once every byte of it is on disk.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace common {

// The exit statuses of all three commands (README, "Exit statuses").
namespace exit_status {
constexpr int ok = 0;
constexpr int internal_error = 1;  // a bug: please report it
constexpr int bad_input = 2;       // a config, a path or an input file the command cannot use
constexpr int run_failed = 3;      // the dynamics failed (overlap, inelastic collapse)
constexpr int write_failed = 4;    // the output could not be written (disk full, I/O error, quota)
constexpr int busy = 5;            // another live process is writing the same output
constexpr int interrupted = 130;   // stopped by SIGINT or SIGTERM after saving what can be resumed
}  // namespace exit_status

// A path the command must not or cannot use (exit 2).
struct BadPath : std::runtime_error {
    using std::runtime_error::runtime_error;
};
// A write, flush, sync or rename that failed (exit 4).
struct WriteFailed : std::runtime_error {
    using std::runtime_error::runtime_error;
};
// The output is locked by another live process (exit 5).
struct OutputBusy : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Refuses, with BadPath, an input that is empty, missing, a directory or not a regular file
// (a device node, a FIFO). `what` names the role in the message ("config", "run file").
void check_input_file(const std::string& path, const std::string& what);

// Refuses, with BadPath, an output path that is empty or ends in '/', names a directory or an
// existing file that is not regular (a device node, a FIFO, a link to one), lies in a missing or
// unwritable directory, or is the same file (same device and inode) as one of `inputs`.
void check_output_path(const std::string& path, const std::vector<std::string>& inputs = {});

// The temporary name a file is written under before it is renamed to `path`.
std::string partial_path(const std::string& path);

// An exclusive lock on writing `path`, held as long as the object lives: an flock on PATH.lock,
// which records the holder's pid. The kernel drops the lock of a process that dies, so a lock
// file (and a PATH.partial) left by a killed writer is simply taken over. Throws OutputBusy
// naming the live holder, and BadPath where the lock file cannot be made.
class OutputLock {
public:
    explicit OutputLock(const std::string& path);
    ~OutputLock();
    OutputLock(const OutputLock&) = delete;
    OutputLock& operator=(const OutputLock&) = delete;

private:
    std::string lock_path_;
    int fd_ = -1;
};

// Makes `partial` durable (fsync) and renames it to `path`, then syncs the directory. On failure
// the partial file is removed and WriteFailed names `path` and the reason (e.g. the disk is full).
void commit_partial(const std::string& partial, const std::string& path);

// Writes `bytes` to `path` atomically: PATH.partial, checked write, fsync, rename. `path` = "-"
// writes to standard output instead (checked as well). Throws WriteFailed, leaving nothing
// under either name.
void write_file_atomically(const std::string& path, std::string_view bytes);
// The same for a file made of several pieces, written in order without joining them in memory.
void write_file_atomically(const std::string& path, const std::vector<std::string_view>& pieces);

// Past a file-size limit (ulimit -f) a write should fail with EFBIG, reported as exit 4, rather
// than kill the process with SIGXFSZ in the middle of a file: every command calls this first.
void ignore_file_size_signal();

// "the disk is full" for ENOSPC and the like, else strerror: the reason a write failed.
std::string describe_write_error(int error_number);

}  // namespace common
