// Checkpoints: the complete state of a run in one binary file, so that a resumed run continues
// exactly where the saved one stood and writes the same bytes as a run never interrupted.
// Layout: magic, format version, the SHA-256 of the canonical config, the payload length, the
// payload, and the SHA-256 of the payload; a truncated or corrupt file is refused, never used.
#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace edmd {

struct CheckpointError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Appends plain values and vectors of plain values to a byte string.
class StateWriter {
public:
    template <typename T>
    void put(const T& value) {
        static_assert(std::is_trivially_copyable_v<T>);
        bytes_.append(reinterpret_cast<const char*>(&value), sizeof(T));
    }
    template <typename T, typename Allocator>
    void put(const std::vector<T, Allocator>& values) {
        put(static_cast<std::uint64_t>(values.size()));
        // Plain values in one append (the same bytes as one by one): a large run's state is
        // gigabytes, and it must be saved inside a scheduler's grace period.
        if constexpr (std::is_trivially_copyable_v<T>)
            bytes_.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
        else
            for (const T& v : values) put(v);
    }
    void put(const std::string& text) {
        put(static_cast<std::uint64_t>(text.size()));
        bytes_ += text;
    }
    template <typename T>
    void io(const T& value) { put(value); }  // the name a shared save/restore routine calls
    const std::string& bytes() const { return bytes_; }

private:
    std::string bytes_;
};

// Reads back what a StateWriter wrote, in the same order; throws CheckpointError on a short read.
class StateReader {
public:
    explicit StateReader(std::string_view bytes) : bytes_(bytes) {}
    template <typename T>
    void get(T& value) {
        static_assert(std::is_trivially_copyable_v<T>);
        need(sizeof(T));
        std::memcpy(&value, bytes_.data() + at_, sizeof(T));
        at_ += sizeof(T);
    }
    template <typename T, typename Allocator>
    void get(std::vector<T, Allocator>& values) {
        std::uint64_t count = 0;
        get(count);
        if (count > (bytes_.size() - at_) / std::max<std::size_t>(sizeof(T), 1) + 1)
            throw CheckpointError("checkpoint: a list is longer than the file");
        values.resize(count);
        if constexpr (std::is_trivially_copyable_v<T>) {
            need(count * sizeof(T));
            std::memcpy(values.data(), bytes_.data() + at_, count * sizeof(T));
            at_ += count * sizeof(T);
        } else {
            for (T& v : values) get(v);
        }
    }
    void get(std::string& text) {
        std::uint64_t count = 0;
        get(count);
        need(count);
        text.assign(bytes_.data() + at_, count);
        at_ += count;
    }
    template <typename T>
    void io(T& value) { get(value); }
    bool done() const { return at_ == bytes_.size(); }

private:
    void need(std::size_t n) const {
        if (bytes_.size() - at_ < n) throw CheckpointError("checkpoint: the state ends early");
    }
    std::string_view bytes_;
    std::size_t at_ = 0;
};

// Writes atomically (temporary file, checked writes, fsync, rename; common::WriteFailed when the
// disk is full, leaving the previous checkpoint in place). `engine` names the edsim that wrote it: only the
// same engine can resume a run and give the bytes of an uninterrupted one.
void write_checkpoint(const std::string& path, const std::string& config_sha256, const std::string& engine,
                      const std::string& payload);
// The payload, after checking the magic, format, engine, config hash and checksum.
std::string read_checkpoint(const std::string& path, const std::string& config_sha256, const std::string& engine);

}  // namespace edmd
