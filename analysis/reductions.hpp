// The tables `edstat vacf` and `edstat msd` write (definitions in DESIGN.md).
#pragma once

#include <string>
#include <vector>

#include "blocks.hpp"
#include "fit.hpp"
#include "run_data.hpp"
#include "table.hpp"

namespace analysis {

// Enskog's mean free time 1 / (4 ρ g(d) √(πT)) with the Carnahan–Starling contact value.
double enskog_mean_free_time(double packing_fraction, double temperature);

// ψ_xx, ψ_yy, ψ_zz, ψ_xy, the isotropic ψ, the x–z average ψ_xz and the raw isotropic correlation,
// each with its jackknife error; time in τ and scaled (γ̇t under shear, t/t_E at rest).
Table vacf_table(const std::vector<RunData>& runs, const std::string& command, const PoolOptions& options = {});

// MSD_x (affine-free), MSD_y, MSD_z with errors, and the local slopes d ln MSD / d ln t.
Table msd_table(const std::vector<RunData>& runs, const std::string& command, const PoolOptions& options = {});

// Global Q6 above which a run's final state counts as crystallised (FCC 0.575, a fluid of 500 ~0.03).
inline constexpr double crystallised_q6 = 0.2;

// D = (1/6) d⟨|Δr|²⟩/dt, least squares over the lags in [t_max/10, t_max] with data in every block.
double diffusion_coefficient(const RunData& run);

// The result of a fit as a one-row table, with its errors from the data where the input had
// replicates (fit.hpp); for a power law the header also says whether the local exponent shows a
// power-law range and how many errors the exponent lies from 3/2, 5/2, 7/2 and 15/4.
Table fit_table(const FitResult& fit, const FitErrors& errors, const std::string& command, const std::string& input,
                const std::string& column);

// Planar q6 in the vorticity (x–z) and shear (x–y) planes over all slabs of thickness 1 d and all
// snapshots of the runs, with the noise floor 1/√bonds; the header adds the global Q6 and the
// crystal-like fraction over the snapshots. `gr` receives the slabs' 2D g(r) for both planes.
Table q6_table(const std::vector<std::string>& paths, const std::string& command, Table* gr, bool fluid_only = false);

// One row per run, in the order of DESIGN.md's summary columns.
// std/mean of the sphere count in 10 slabs across y (positions [N][3]); sqrt(9/N) for random spheres.
double density_contrast(const std::vector<double>& positions, double box_length);
// Shear banding or a plug shows as a mean velocity profile that is not γ̇ (y − L/2): the rms over
// 10 slabs in y of the slab mean of v_x − γ̇ (y − L/2), in d/τ (compare with sqrt(10 T / N), what
// thermal noise alone gives).
double profile_deviation(const std::vector<double>& positions, const std::vector<double>& velocities,
                         double box_length, double shear_rate);

Table summary_table(const std::vector<RunData>& runs, const std::string& command, bool wall_clock = true);

}  // namespace analysis
