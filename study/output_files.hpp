// The files edpreset writes, held in memory until the whole preset has been checked, then written
// together: nothing is written for a preset that is refused.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace preset {

struct OutputFile {
    std::filesystem::path relative_path;  // under the output directory
    std::string text;
};

// Writes every file under `out_dir` (made if missing) in the order given, each atomically
// (common::write_file_atomically) and only where its text differs from what the file holds, so
// that a file's modification time says when its content last changed. Two edpreset processes on
// one output directory take turns (an flock on preset.mk.lock), so they never share a .partial
// file. Throws common::BadPath for an output directory that is not a directory, and
// common::WriteFailed when a write fails.
void write_outputs(const std::filesystem::path& out_dir, const std::vector<OutputFile>& files);

}  // namespace preset
