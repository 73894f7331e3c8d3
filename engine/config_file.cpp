#include "config_file.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "start_file.hpp"

namespace edmd {

RunConfig parse_config(const std::string& toml_text, const std::string& source, const std::string& folder) {
    StatedConfig read = read_config_keys(toml_text, source);
    if (read.config.start == "file") {
        // N, φ and T0 come from the file; the config may state them only in agreement with it.
        resolve_file_start(read.config, {read.states("particles"), read.states("packing_fraction"), read.states("temperature")},
                           source, folder);
    }
    validate(read.config, source);
    return read.config;
}

RunConfig load_config(const std::string& path) {
    if (path.empty()) throw ConfigError("the config path is empty");
    if (!std::filesystem::is_regular_file(path))
        throw ConfigError(path + ": the config is not a regular file (missing, a directory or a device)");
    // A config is a few hundred bytes; a huge file is not one (and must not be read whole).
    constexpr std::uintmax_t largest_config = 1 << 20;
    std::error_code error;
    if (std::filesystem::file_size(path, error) > largest_config)
        throw ConfigError(path + ": the config is larger than 1 MiB, which no config is");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw ConfigError(path + ": cannot open the config file");
    std::ostringstream text;
    text << in.rdbuf();
    return parse_config(text.str(), path, std::filesystem::path(path).parent_path().string());
}

}  // namespace edmd
