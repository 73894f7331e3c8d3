// The order table `edstat q6` writes: planar q6 and ψ6² with their floors, layering, global Q6.
#pragma once

#include <string>
#include <vector>

#include "table.hpp"

namespace analysis {

// Planar q6 in the vorticity (x–z) and shear (x–y) planes over all slabs of thickness 1 d and all
// snapshots of the runs, with the noise floor 1/√bonds; the header adds the global Q6 and the
// crystal-like fraction over the snapshots. `gr` receives the slabs' 2D g(r) for both planes.
Table q6_table(const std::vector<std::string>& paths, const std::string& command, Table* gr, bool fluid_only = false);

}  // namespace analysis
