// A preset expanded: its run configs, the make fragment and the ladder list, as texts.
#pragma once

#include <filesystem>
#include <vector>

#include "output_files.hpp"

namespace preset {

// Reads and checks the preset at `preset_path` (and the presets it is based on) and returns the
// files edpreset writes, in the order to write them (preset.mk last, as make's target). Throws
// PresetError or common::BadPath for anything it cannot use, naming the file and the key.
std::vector<OutputFile> expand_preset(const std::filesystem::path& preset_path);

}  // namespace preset
