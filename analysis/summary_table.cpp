// The summary table, one row per run (`edstat summary`), and the per-run numbers it reports.
#include "summary_table.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "blocks.hpp"
#include "crystallisation.hpp"
#include "hard_spheres.hpp"
#include "order.hpp"

namespace analysis {

double diffusion_coefficient(const RunData& run) {
    if (run.msd.lag.empty()) return std::nan("");
    const PooledBlocks pooled = pool({run}, false);
    const std::vector<std::size_t> lags = complete_lags(pooled);
    if (lags.size() < 3) return std::nan("");
    const std::vector<double> mean = block_means(pooled, -1);
    const double t_max = pooled.lag[lags.back()];
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int points = 0;
    for (const std::size_t k : lags) {
        const double t = pooled.lag[k];
        if (t < 0.1 * t_max) continue;
        const double msd = mean[3 * k] + mean[3 * k + 1] + mean[3 * k + 2];
        sx += t; sy += msd; sxx += t * t; sxy += t * msd;
        ++points;
    }
    if (points < 2) return std::nan("");
    return (points * sxy - sx * sy) / (points * sxx - sx * sx) / 6.0;
}

// Clustering shows as bands of high and low density across the gradient direction: the spread of
// the sphere count over 10 slabs in y, relative to its mean, against sqrt((10 − 1)/N), which a
// uniform random arrangement gives (multinomial counts).
double density_contrast(const std::vector<double>& positions, double box_length) {
    constexpr int slabs = 10;
    std::array<double, slabs> count{};
    const std::size_t n = positions.size() / 3;
    for (std::size_t i = 0; i < n; ++i) {
        const double y = positions[3 * i + 1] - box_length * std::floor(positions[3 * i + 1] / box_length);
        count[std::min(slabs - 1, static_cast<int>(y / box_length * slabs))] += 1.0;
    }
    const double mean = static_cast<double>(n) / slabs;
    double variance = 0.0;
    for (const double c : count) variance += (c - mean) * (c - mean) / slabs;
    return std::sqrt(variance) / mean;
}

double profile_deviation(const std::vector<double>& positions, const std::vector<double>& velocities,
                         double box_length, double shear_rate) {
    constexpr int slabs = 10;
    std::array<double, slabs> sum{}, count{};
    const std::size_t n = positions.size() / 3;
    for (std::size_t i = 0; i < n; ++i) {
        const double y = positions[3 * i + 1] - box_length * std::floor(positions[3 * i + 1] / box_length);
        const int slab = std::min(slabs - 1, static_cast<int>(y / box_length * slabs));
        sum[slab] += velocities[3 * i] - shear_rate * (y - 0.5 * box_length);
        count[slab] += 1.0;
    }
    double square = 0.0;
    int filled = 0;
    for (int k = 0; k < slabs; ++k)
        if (count[k] > 0) {
            square += (sum[k] / count[k]) * (sum[k] / count[k]);
            ++filled;
        }
    return filled > 0 ? std::sqrt(square / filled) : std::nan("");
}

namespace {

// The production blocks of a run that a fluid-only pool keeps; NaN for a file without block records.
double fluid_block_count(const RunData& run, double crystallised_at) {
    const std::size_t blocks = run.totals.block_end_time.size();
    if (blocks == 0) return std::nan("");
    const std::vector<bool> keep = fluid_blocks(run, static_cast<int>(blocks), crystallised_at);
    return static_cast<double>(std::count(keep.begin(), keep.end(), true));
}

}  // namespace

Table summary_table(const std::vector<RunData>& runs, const std::string& command, bool wall_clock) {
    Table table;
    table.notes = {command,
                   "one row per run; Z = P / (rho T) with P the trace/3 of the production pressure tensor; Z_CS "
                   "Carnahan-Starling (elastic runs only); mean_free_time = 1 / collision_rate per particle; "
                   "D from the MSD slope; Q6 global Steinhardt of the final state, crystallised if Q6 > " +
                       format_number(common::crystallised_q6) + "; "
                   "solid_fraction_max = the largest fraction of solid-like spheres (ten Wolde-Frenkel: q6.q6 > 0.7 "
                   "on >= 7 bonds below 1.4 d) among the crystallisation watch's records from the start of "
                   "production on; crystallised_at = the time of its first record, from t = 0 on, above " +
                       format_number(crystallised_solid_fraction) + " (nan: none; an FCC start reads 0); fluid_blocks = the production blocks ending before it "
                   "(what a fluid-only pool keeps; nan without block records); "
                   "Pxy_err from the thermo series: the scatter of 10 batch means over sqrt(10); "
                   "density_contrast = std/mean of the sphere count in 10 slabs across y of the final state "
                   "(clustering), beside density_contrast_random = sqrt(9/N) of a uniform random arrangement; "
                   "profile_deviation = rms over 10 slabs in y of the slab mean of v_x - shear_rate (y - L/2) in the "
                   "final state (shear banding), beside profile_deviation_random = sqrt(10 T/N) of thermal noise alone",
                   wall_clock ? "collisions_per_s and wall_s are wall-clock measurements and differ between identical runs"
                              : "wall-clock columns (collisions_per_s, wall_s) left out: this table is reproducible"};
    table.columns = {{"run", ""},         {"phi", "1"},         {"restitution", "1"}, {"shear_rate", "1/tau"},
                     {"N", "1"},          {"seed", "1"},        {"T", "m d^2/tau^2"}, {"T_over_shear2", "m d^2"},
                     {"Z", "1"},          {"Z_CS", "1"},        {"Pxx", "m/(d tau^2)"}, {"Pyy", "m/(d tau^2)"},
                     {"Pzz", "m/(d tau^2)"}, {"Pxy", "m/(d tau^2)"}, {"Pxy_err", "m/(d tau^2)"}, {"collision_rate", "1/tau"},
                     {"mean_free_time", "tau"}, {"mean_free_time_enskog", "tau"}, {"D", "d^2/tau"}, {"Q6", "1"},
                     {"crystallised", "1"}, {"solid_fraction_max", "1"}, {"crystallised_at", "tau"}, {"fluid_blocks", "1"}, {"overlaps", "1"}, {"max_overlap", "d"}, {"density_contrast", "1"},
                     {"density_contrast_random", "1"}, {"profile_deviation", "d/tau"},
                     {"profile_deviation_random", "d/tau"}, {"collisions_per_s", "1/s"}, {"wall_s", "s"}};
    for (const RunData& run : runs) {
        const StatePoint& s = run.state;
        const RunTotals& t = run.totals;
        const double rho = common::number_density(s.packing_fraction);
        const double pressure = (t.pressure[0] + t.pressure[4] + t.pressure[8]) / 3.0;
        const double phi = s.packing_fraction;
        const double z_cs = s.shear_rate == 0.0 && s.restitution == 1.0
                                ? common::carnahan_starling_z(phi)
                                : std::nan("");
        std::vector<Point> positions(t.final_positions.size() / 3);
        for (std::size_t i = 0; i < positions.size(); ++i)
            positions[i] = {t.final_positions[3 * i], t.final_positions[3 * i + 1], t.final_positions[3 * i + 2]};
        const double q6 = steinhardt_q6(positions, {t.box_length, t.final_offset});
        const Crystallisation watch = crystallisation(solid_fraction_series(run));
        if (!t.solid_fraction.present)
            table.notes.push_back(std::filesystem::path(run.path).filename().string() +
                                  ": no crystallisation watch in the file (an older edsim): solid fractions of its "
                                  "stored snapshots instead, none at t = 0");
        table.row_labels.push_back(std::filesystem::path(run.path).stem().string());
        table.rows.push_back({phi, s.restitution, s.shear_rate, static_cast<double>(s.particles),
                              static_cast<double>(s.seed), run.temperature,
                              s.shear_rate > 0 ? run.temperature / (s.shear_rate * s.shear_rate) : std::nan(""),
                              pressure / (rho * run.temperature), z_cs, t.pressure[0], t.pressure[4], t.pressure[8],
                              t.pressure[1], t.pressure_xy_error, t.collision_frequency, 1.0 / t.collision_frequency,
                              common::enskog_mean_free_time(phi, run.temperature), diffusion_coefficient(run), q6,
                              q6 > common::crystallised_q6 ? 1.0 : 0.0, watch.production_max, watch.crystallised_at,
                              fluid_block_count(run, watch.crystallised_at), static_cast<double>(t.overlaps), t.max_overlap,
                              density_contrast(t.final_positions, t.box_length),
                              std::sqrt(9.0 / static_cast<double>(s.particles)),
                              profile_deviation(t.final_positions, t.final_velocities, t.box_length, s.shear_rate),
                              std::sqrt(10.0 * run.temperature / static_cast<double>(s.particles)), t.collisions_per_second,
                              t.wall_seconds});
        if (!wall_clock) table.rows.back().resize(table.rows.back().size() - 2);
    }
    if (!wall_clock) table.columns.resize(table.columns.size() - 2);
    return table;
}

}  // namespace analysis
