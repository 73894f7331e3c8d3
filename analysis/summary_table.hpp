// The summary table `edstat summary` writes, and the per-run numbers in its columns.
#pragma once

#include <string>
#include <vector>

#include "run_data.hpp"
#include "table.hpp"

namespace analysis {

// D = (1/6) d⟨|Δr|²⟩/dt, least squares over the lags in [t_max/10, t_max] with data in every block.
double diffusion_coefficient(const RunData& run);

// std/mean of the sphere count in 10 slabs across y (positions [N][3]); sqrt(9/N) for random spheres.
double density_contrast(const std::vector<double>& positions, double box_length);
// Shear banding or a plug shows as a mean velocity profile that is not γ̇ (y − L/2): the rms over
// 10 slabs in y of the slab mean of v_x − γ̇ (y − L/2), in d/τ (compare with sqrt(10 T / N), what
// thermal noise alone gives).
double profile_deviation(const std::vector<double>& positions, const std::vector<double>& velocities,
                         double box_length, double shear_rate);

// One row per run, in the order of docs/design.md's summary columns.
Table summary_table(const std::vector<RunData>& runs, const std::string& command, bool wall_clock = true);

}  // namespace analysis
