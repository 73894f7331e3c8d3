// The run file: one HDF5 file per run, laid out after H5MD 1.0 (de Buyl, Colberg & Höfling,
// Comput. Phys. Commun. 185, 1546 (2014)); see docs/design.md and engine/README.md.
#pragma once

#include <string>

#include "run.hpp"
#include "version.hpp"

namespace edmd {

// Writes `path` atomically: everything goes to a temporary file beside it, renamed at the end, so an
// interrupted write never leaves a half file under the final name.
void write_run_file(const std::string& path, const RunResult& run);

}  // namespace edmd
