// A run's config as edsim reads it: the TOML keys (config.hpp), the file start they name resolved
// and checked (start_file.hpp), then the cross-key rules. It sits above both, so that neither of
// them depends on the other's caller.
#pragma once

#include <string>

#include "config.hpp"

namespace edmd {

// Parse and validate a config from TOML text; `source` names it in error messages. A relative
// start_file is found from `folder` ("" = the current directory); load_config passes the config's
// folder. With start = "file" the file is read and checked here, so `edsim check` refuses it too.
RunConfig parse_config(const std::string& toml_text, const std::string& source, const std::string& folder = "");
RunConfig load_config(const std::string& path);

}  // namespace edmd
