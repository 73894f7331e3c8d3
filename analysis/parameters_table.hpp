// The parameters table (`edstat summary --parameters`): one row per run, what it was made with
// (from the config stored in the run file) and the hard-sphere values of its state point
// (common/hard_spheres.hpp), so that the study's scripts read them and never recompute them.
#pragma once

#include <string>
#include <vector>

#include "run_data.hpp"
#include "table.hpp"

namespace analysis {

Table parameters_table(const std::vector<RunParameters>& runs, const std::string& command);

}  // namespace analysis
