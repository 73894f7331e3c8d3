#include "checkpoint.hpp"

#include <algorithm>
#include <fstream>

#include "output_file.hpp"
#include "sha256.hpp"

namespace edmd {

namespace {

constexpr char magic[8] = {'E', 'D', 'S', 'I', 'M', 'C', 'K', 'P'};
constexpr std::uint32_t format_version = 5;  // 2: the engine version in the header; 3: cell capacity;
                                              // 4: the collision rule, box and shear rate apart;
                                              // 5: the virtual camera's frames

}  // namespace

void write_checkpoint(const std::string& path, const std::string& config_sha256, const std::string& engine,
                      const std::string& payload) {
    StateWriter header;
    header.put(format_version);
    header.put(engine);
    header.put(config_sha256);
    header.put(static_cast<std::uint64_t>(payload.size()));
    const std::string checksum = common::sha256_hex(payload);
    common::write_file_atomically(path, {std::string_view(magic, sizeof magic), header.bytes(), payload, checksum});
}

namespace {

// The whole file in one string, read once (a checkpoint of a large run is gigabytes).
std::string read_whole(const std::string& path) {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) throw CheckpointError(path + ": no checkpoint to resume from");
    const std::streamoff size = in.tellg();
    std::string bytes(static_cast<std::size_t>(std::max<std::streamoff>(size, 0)), '\0');
    in.seekg(0);
    if (!in.read(bytes.data(), static_cast<std::streamsize>(bytes.size())))
        throw CheckpointError(path + ": cannot read the checkpoint");
    return bytes;
}

}  // namespace

std::string read_checkpoint(const std::string& path, const std::string& config_sha256, const std::string& engine) {
    std::string bytes = read_whole(path);
    if (bytes.size() < sizeof magic || bytes.compare(0, sizeof magic, magic, sizeof magic) != 0)
        throw CheckpointError(path + ": not an edsim checkpoint");
    const std::string_view rest = std::string_view(bytes).substr(sizeof magic);
    StateReader reader(rest);
    std::uint32_t version = 0;
    std::string sha, written_by;
    std::uint64_t length = 0;
    try {
        reader.get(version);
    } catch (const CheckpointError& e) {
        throw CheckpointError(path + ": the checkpoint is truncated or corrupt (" + e.what() + ")");
    }
    if (version != format_version)
        throw CheckpointError(path + ": checkpoint format " + std::to_string(version) + ", this edsim reads " +
                              std::to_string(format_version) + " (another edsim wrote it): run without --resume");
    try {
        reader.get(written_by);
        reader.get(sha);
        reader.get(length);
    } catch (const CheckpointError& e) {
        throw CheckpointError(path + ": the checkpoint is truncated or corrupt (" + e.what() + ")");
    }
    if (written_by != engine)
        throw CheckpointError(path + ": the checkpoint was written by edsim " + written_by + ", this is " + engine +
                              "; resuming would not give the bytes of an uninterrupted run: delete " + path +
                              " and run again without --resume");
    if (sha != config_sha256)
        throw CheckpointError(path + ": the checkpoint was made from another config (SHA-256 " + sha +
                              "): delete " + path + " to start this config afresh");
    const std::size_t header = 4 + 8 + written_by.size() + 8 + sha.size() + 8;
    if (length > rest.size() || rest.size() != header + length + 64)
        throw CheckpointError(path + ": the checkpoint is truncated or corrupt (its size is wrong)");
    if (common::sha256_hex(rest.substr(header, length)) != rest.substr(header + length))
        throw CheckpointError(path + ": the checkpoint is corrupt (its checksum does not match)");
    // The payload in place: drop the header in front and the checksum behind, without a copy.
    bytes.erase(0, sizeof magic + header);
    bytes.resize(length);
    return bytes;
}

}  // namespace edmd
