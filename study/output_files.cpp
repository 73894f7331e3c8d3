#include "output_files.hpp"

#include <chrono>
#include <fstream>
#include <optional>
#include <sstream>
#include <system_error>
#include <thread>

#include "output_file.hpp"

namespace preset {

namespace {

namespace fs = std::filesystem;

// The current text of `path`, or nothing when it is not a readable regular file.
std::optional<std::string> current_text(const fs::path& path) {
    std::error_code error;
    if (!fs::is_regular_file(path, error)) return std::nullopt;
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    if (!in) return std::nullopt;
    return text.str();
}

void write_if_changed(const fs::path& path, const std::string& text) {
    if (current_text(path) == text) return;
    common::write_file_atomically(path.string(), text);
}

// Makes `dir` (and its parents) a directory, refusing a path that names something else.
void make_directory(const fs::path& dir) {
    std::error_code error;
    if (fs::exists(dir, error) && !fs::is_directory(dir, error))
        throw common::BadPath(dir.string() + ": the output directory exists and is not a directory");
    fs::create_directories(dir, error);
    if (error) throw common::WriteFailed(dir.string() + ": cannot make the directory: " + error.message());
}

// Waits (up to two minutes) for another edpreset writing the same output directory to finish.
common::OutputLock take_turn(const fs::path& out_dir) {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::minutes(2);
    for (;;) {
        try {
            return common::OutputLock((out_dir / "preset.mk").string());
        } catch (const common::OutputBusy&) {
            if (std::chrono::steady_clock::now() > give_up) throw;
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
    }
}

}  // namespace

void write_outputs(const fs::path& out_dir, const std::vector<OutputFile>& files) {
    make_directory(out_dir);
    const common::OutputLock lock = take_turn(out_dir);
    for (const OutputFile& file : files) {
        const fs::path path = out_dir / file.relative_path;
        make_directory(path.parent_path());
        write_if_changed(path, file.text);
    }
}

}  // namespace preset
