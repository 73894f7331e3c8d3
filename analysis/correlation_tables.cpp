// The correlation tables: ψ(t) for `edstat vacf` and the MSD for `edstat msd`, from pooled blocks.
#include "correlation_tables.hpp"

#include <cmath>
#include <filesystem>
#include <utility>

#include "crystallisation.hpp"
#include "hard_spheres.hpp"

namespace analysis {

namespace {

std::vector<std::string> header(const std::vector<RunData>& runs, const std::string& command, const std::string& what,
                                const PooledBlocks& pooled, const PoolOptions& options) {
    std::vector<std::string> notes = {command, what};
    const StatePoint& s = runs.front().state;
    notes.push_back("state point: N = " + std::to_string(s.particles) + ", phi = " + format_number(s.packing_fraction) +
                    ", restitution = " + format_number(s.restitution) + ", shear_rate = " + format_number(s.shear_rate));
    for (const RunData& run : runs)
        notes.push_back("input: " + std::filesystem::path(run.path).filename().string() + " seed " +
                        std::to_string(run.state.seed) + " config sha256 " + run.config_sha256);
    if (options.fluid_only) {
        std::string kept;
        int blocks = 0;
        for (const PooledBlocks::Kept& k : pooled.kept) {
            kept += (kept.empty() ? "" : ", ") + k.run + " " + std::to_string(k.kept) + " of " + std::to_string(k.blocks);
            blocks += k.blocks;
        }
        notes.push_back("fluid blocks only: a block ending at or after its run's crystallised_at (the first solid-fraction "
                        "record above " + format_number(crystallised_solid_fraction) + ") is dropped; kept " +
                        std::to_string(pooled.blocks) + " of " + std::to_string(blocks) + ": " + kept);
    }
    notes.push_back(options.jackknife_runs
                        ? "errors: delete-one-run jackknife over the " + std::to_string(pooled.groups) +
                              " inputs with blocks (independent replicas)"
                        : "errors: delete-one-block jackknife over the " + std::to_string(pooled.blocks) +
                              " production blocks of all inputs");
    return notes;
}

// The scaled time and its column: γ̇t under shear; t/t_E at rest (t_E from the pooled temperature).
std::pair<Column, double> time_scale(const std::vector<RunData>& runs) {
    const StatePoint& s = runs.front().state;
    if (s.shear_rate > 0) return {{"shear_strain", "1"}, s.shear_rate};
    double temperature = 0.0;
    for (const RunData& run : runs) temperature += run.temperature / static_cast<double>(runs.size());
    return {{"t_over_tE", "1"}, 1.0 / common::enskog_mean_free_time(s.packing_fraction, temperature)};
}

// The start both tables share: pooled blocks, the header, and the two time columns.
struct TableStart {
    PooledBlocks pooled;
    Table table;
    double scale;
};

TableStart start_table(const std::vector<RunData>& runs, const std::string& command, bool vacf,
                       const std::string& definitions, const PoolOptions& options) {
    TableStart s{pool(runs, vacf, options), {}, 0.0};
    s.table.notes = header(runs, command, definitions, s.pooled, options);
    const auto [scaled, scale] = time_scale(runs);
    s.table.columns = {{"t", "tau"}, scaled};
    s.scale = scale;
    return s;
}

}  // namespace

Table vacf_table(const std::vector<RunData>& runs, const std::string& command, const PoolOptions& options) {
    auto [pooled, table, scale] =
        start_table(runs, command, true,
                    "psi_ab(t) = <du_a(t0+t) du_b(t0)> / <du_a(t0) du_b(t0)>, du the velocity less the mean flow; "
                    "psi isotropic (trace), psi_xz the x-z average; corr = trace / 3, unnormalised",
                    options);
    table.notes.push_back("psi_exponent = -d ln|psi| / d ln t from the lags either side; psi_jk<b>: psi with jackknife "
                          "group b (a block, or a run) left out (the jackknife replicates a fit refits for its errors)");
    const Jackknife jackknife(pooled);
    for (const char* name : {"psi", "psi_xx", "psi_yy", "psi_zz", "psi_xy", "psi_xz", "corr", "psi_exponent"}) {
        table.columns.push_back({name, std::string(name) == "corr" ? "d^2/tau^2" : "1"});
        table.columns.push_back({std::string(name) + "_err", std::string(name) == "corr" ? "d^2/tau^2" : "1"});
    }
    for (int b = 1; b <= jackknife.count(); ++b) table.columns.push_back({"psi_jk" + std::to_string(b), "1"});
    // Components of the 3×3 correlation: xx = 0, xy = 1, yy = 4, zz = 8.
    auto ratio = [](std::size_t lag, std::vector<int> comps) {
        return [lag, comps](const std::vector<double>& m) {
            double now = 0.0, start = 0.0;
            for (const int c : comps) {
                now += m[9 * lag + c];
                start += m[c];
            }
            return now / start;
        };
    };
    const std::vector<std::size_t> lags = complete_lags(pooled);
    for (std::size_t at = 0; at < lags.size(); ++at) {
        const std::size_t k = lags[at];
        std::vector<double> row = {pooled.lag[k], pooled.lag[k] * scale};
        const std::vector<std::vector<int>> sets = {{0, 4, 8}, {0}, {4}, {8}, {1}, {0, 8}};
        for (const auto& set : sets) {
            const Estimate e = jackknife.estimate(ratio(k, set));
            row.insert(row.end(), {e.value, e.error});
        }
        const Estimate raw = jackknife.estimate([k](const std::vector<double>& m) {
            return (m[9 * k] + m[9 * k + 4] + m[9 * k + 8]) / 3.0;
        });
        row.insert(row.end(), {raw.value, raw.error});
        // The local exponent over the neighbouring lags (one-sided at the ends; none at t = 0).
        const std::size_t before = at > 0 && pooled.lag[lags[at - 1]] > 0 ? lags[at - 1] : k;
        const std::size_t after = at + 1 < lags.size() ? lags[at + 1] : k;
        if (before != after && pooled.lag[before] > 0) {
            auto exponent = [&](const std::vector<double>& m) {
                const double at_before = ratio(before, {0, 4, 8})(m), at_after = ratio(after, {0, 4, 8})(m);
                return -(std::log(std::fabs(at_after)) - std::log(std::fabs(at_before))) /
                       (std::log(pooled.lag[after]) - std::log(pooled.lag[before]));
            };
            const Estimate e = jackknife.estimate(exponent);
            row.insert(row.end(), {e.value, e.error});
        } else {
            row.insert(row.end(), {std::nan(""), std::nan("")});
        }
        const std::vector<double> replicates = jackknife.replicates(ratio(k, {0, 4, 8}));
        row.insert(row.end(), replicates.begin(), replicates.end());
        table.rows.push_back(row);
    }
    return table;
}

Table msd_table(const std::vector<RunData>& runs, const std::string& command, const PoolOptions& options) {
    auto [pooled, table, scale] =
        start_table(runs, command, false,
                    "MSD_x of the affine-free displacement (integral of du_x dt), MSD_y and MSD_z of the unwrapped "
                    "positions; slope = d ln MSD / d ln t from the neighbouring lags",
                    options);
    const Jackknife jackknife(pooled);
    for (const char* axis : {"x", "y", "z"}) {
        table.columns.push_back({std::string("msd_") + axis, "d^2"});
        table.columns.push_back({std::string("msd_") + axis + "_err", "d^2"});
    }
    for (const char* axis : {"x", "y", "z"}) table.columns.push_back({std::string("slope_") + axis, "1"});
    const std::vector<std::size_t> lags = complete_lags(pooled);
    const std::vector<double> mean = block_means(pooled, -1);
    for (std::size_t n = 0; n < lags.size(); ++n) {
        const std::size_t k = lags[n];
        if (pooled.lag[k] <= 0.0) continue;  // the zero lag has no displacement and no log
        std::vector<double> row = {pooled.lag[k], pooled.lag[k] * scale};
        for (int a = 0; a < 3; ++a) {
            const Estimate e = jackknife.estimate([k, a](const std::vector<double>& m) { return m[3 * k + a]; });
            row.insert(row.end(), {e.value, e.error});
        }
        for (int a = 0; a < 3; ++a) {
            const std::size_t lo = n > 0 && pooled.lag[lags[n - 1]] > 0 ? lags[n - 1] : k;
            const std::size_t hi = n + 1 < lags.size() ? lags[n + 1] : k;
            const double slope = hi == lo ? std::nan("")
                                          : std::log(mean[3 * hi + a] / mean[3 * lo + a]) /
                                                std::log(pooled.lag[hi] / pooled.lag[lo]);
            row.push_back(slope);
        }
        table.rows.push_back(row);
    }
    return table;
}

}  // namespace analysis
