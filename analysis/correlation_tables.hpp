// The correlation tables `edstat vacf` and `edstat msd` write (definitions in docs/design.md).
#pragma once

#include <string>
#include <vector>

#include "blocks.hpp"
#include "run_data.hpp"
#include "table.hpp"

namespace analysis {

// ψ_xx, ψ_yy, ψ_zz, ψ_xy, the isotropic ψ, the x–z average ψ_xz and the raw isotropic correlation,
// each with its jackknife error; time in τ and scaled (γ̇t under shear, t/t_E at rest).
Table vacf_table(const std::vector<RunData>& runs, const std::string& command, const PoolOptions& options = {});

// MSD_x (affine-free), MSD_y, MSD_z with errors, and the local slopes d ln MSD / d ln t.
Table msd_table(const std::vector<RunData>& runs, const std::string& command, const PoolOptions& options = {});

}  // namespace analysis
