#include "reductions.hpp"

// GCC 12 warns wrongly about std::string concatenation here (GCC bug 105651, fixed in GCC 13).
#pragma GCC diagnostic ignored "-Wrestrict"

#include <gsl/gsl_rng.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "blocks.hpp"
#include "crystallisation.hpp"
#include "fit.hpp"
#include "order.hpp"

namespace analysis {

double enskog_mean_free_time(double packing_fraction, double temperature) {
    const double rho = 6.0 * packing_fraction / std::numbers::pi;
    const double contact = (1.0 - packing_fraction / 2.0) / std::pow(1.0 - packing_fraction, 3);
    return 1.0 / (4.0 * rho * contact * std::sqrt(std::numbers::pi * temperature));
}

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
    return {{"t_over_tE", "1"}, 1.0 / enskog_mean_free_time(s.packing_fraction, temperature)};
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
                   "D from the MSD slope; Q6 global Steinhardt of the final state, crystallised if Q6 > 0.2; "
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
        const double rho = 6.0 * s.packing_fraction / std::numbers::pi;
        const double pressure = (t.pressure[0] + t.pressure[4] + t.pressure[8]) / 3.0;
        const double phi = s.packing_fraction;
        const double z_cs = s.shear_rate == 0.0 && s.restitution == 1.0
                                ? (1 + phi + phi * phi - phi * phi * phi) / std::pow(1 - phi, 3)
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
                              enskog_mean_free_time(phi, run.temperature), diffusion_coefficient(run), q6,
                              q6 > crystallised_q6 ? 1.0 : 0.0, watch.production_max, watch.crystallised_at,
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

namespace analysis {

Table fit_table(const FitResult& fit, const FitErrors& errors, const std::string& command, const std::string& input,
                const std::string& column) {
    Table table;
    const std::string formula = fit.model == "power" ? "A t^(-alpha)"
                              : fit.model == "exp"   ? "A exp(-t/tau)"
                                                     : "A exp(-(t/tau)^beta)";
    const bool from_data = errors.data.degrees_of_freedom >= 1;
    table.notes = {command, "input: " + std::filesystem::path(input).filename().string() + ", column " + column,
                   "model: " + column + " = " + formula + ", weights 1/err^2",
                   "window: " + format_number(fit.t_min) + " .. " + format_number(fit.t_max) + ", " +
                       std::to_string(fit.points) + " points",
                   from_data ? "errors (_err) from the data: the fit repeated on the " +
                                   std::to_string(errors.data.degrees_of_freedom + 1) +
                                   " jackknife replicates of the column; _lo .. _hi the 95 % interval (Student t, " +
                                   std::to_string(errors.data.degrees_of_freedom) + " degrees of freedom)"
                             : "errors (_err) from the model, (J^T W J)^-1: the table has no replicates of the column, "
                               "so no interval from the data (_lo, _hi are nan)",
                   "_syst: the largest change when either window end moves by a factor sqrt(2); _model_err: "
                   "(J^T W J)^-1, which treats the lags as independent"};
    const auto error_of = [&](std::size_t k) { return from_data ? errors.data.errors[k] : fit.errors[k]; };
    if (fit.model == "power") {
        const double alpha = fit.values[1], error = error_of(1);
        table.notes.push_back("alpha = " + format_number(alpha) + " +- " + format_number(error) +
                              (from_data ? ", 95 % interval " + format_number(errors.data.low[1]) + " .. " +
                                               format_number(errors.data.high[1])
                                         : std::string()) +
                              ", window systematic " + format_number(errors.systematic[1]));
        table.notes.push_back(errors.range.found ? "power-law range: the local exponent is flat within its band from " +
                                                       format_number(errors.range.from) + " to " +
                                                       format_number(errors.range.to)
                                                 : "no power-law range: the local exponent is not flat within its band "
                                                   "over half a decade of the window (or the table has no exponent)");
        std::string distances = "errors from alpha to 3/2, 5/2, 7/2, 15/4:";
        for (const double candidate : {1.5, 2.5, 3.5, 3.75})
            distances += " " + format_number(std::round((alpha - candidate) / error * 100.0) / 100.0);
        table.notes.push_back(distances);
    }
    table.columns.push_back({"model", ""});
    for (std::size_t k = 0; k < fit.names.size(); ++k)
        for (const char* suffix : {"", "_err", "_lo", "_hi", "_syst", "_model_err"})
            table.columns.push_back({fit.names[k] + suffix, ""});
    for (const char* name : {"chi2_per_dof", "replicates", "power_law", "flat_from", "flat_to", "points", "t_min", "t_max"})
        table.columns.push_back({name, ""});
    std::vector<double> row;
    const double nan = std::nan("");
    for (std::size_t k = 0; k < fit.names.size(); ++k)
        row.insert(row.end(), {fit.values[k], error_of(k), from_data ? errors.data.low[k] : nan,
                               from_data ? errors.data.high[k] : nan, errors.systematic[k], fit.errors[k]});
    const bool power = fit.model == "power";
    row.insert(row.end(), {fit.chi2_per_dof(), from_data ? errors.data.degrees_of_freedom + 1.0 : 0.0,
                           power ? (errors.range.found ? 1.0 : 0.0) : nan, power && errors.range.found ? errors.range.from : nan,
                           power && errors.range.found ? errors.range.to : nan, static_cast<double>(fit.points), fit.t_min,
                           fit.t_max});
    table.rows.push_back(row);
    table.row_labels.push_back(fit.model);
    return table;
}

}  // namespace analysis

namespace analysis {

namespace {

// Snapshots of several runs are pooled only within one state point.
void require_state_point_of(const Frames& frames, const StatePoint& first, const std::string& first_path) {
    const std::string difference = state_point_difference(frames.state, first);
    if (!difference.empty())
        throw InputError(frames.path + ": another state point than " + first_path + " (" + difference +
                         "; snapshots are pooled per state point)");
}

}  // namespace

Table q6_table(const std::vector<std::string>& paths, const std::string& command, Table* gr, bool fluid_only) {
    if (paths.empty()) throw InputError("no run files given");
    constexpr double thickness = 1.0, cutoff = 1.4, bin = 0.05, profile_bin = 0.05;
    constexpr int bins = 80;
    Table table;
    table.columns = {{"plane", ""}, {"q6", "1"}, {"q6_err", "1"}, {"q6_random", "1"}, {"psi6_squared", "1"},
                     {"psi6_squared_err", "1"}, {"psi6_squared_random", "1"}, {"psi6_squared_random_err", "1"},
                     {"bonds_per_slab", "1"}, {"samples", "1"}, {"layering_peak", "1"}, {"layering_peak_err", "1"},
                     {"layering_peak_y", "d"}, {"layering_sigmas", "1"}};
    std::vector<double> global, crystal;
    std::vector<double> g_xz(bins, 0.0), g_xy(bins, 0.0);
    int frames_seen = 0, frames_stored = 0;
    std::vector<std::vector<double>> q6_samples(2), bond_samples(2), psi6_samples(2), random_q6(2), random_psi6(2);
    // The floor of both estimators, measured: the same slabs with their points placed uniformly at
    // random (a disordered arrangement of the same density), from a fixed seed.
    gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 6);
    std::vector<double> profile_sum, profile_square;
    const char* planes[2] = {"xz", "xy"};
    StatePoint first_state;
    double box_length = 0.0;
    for (const std::string& path : paths) {
        const Frames frames = read_frames(path);
        box_length = frames.box_length;
        if (&path == &paths.front()) first_state = frames.state;
        else require_state_point_of(frames, first_state, paths.front());
        const double L = frames.box_length;
        const int slabs = static_cast<int>(std::floor(L / thickness));
        std::vector<double> centres;
        for (int s = 0; s < slabs; ++s) centres.push_back((s + 0.5) * L / slabs);
        // With fluid_only, the snapshots taken before the run crystallised (as vacf's blocks).
        const double crystallised_at =
            fluid_only ? crystallisation(solid_fraction_series(read_run(path, false, false))).crystallised_at : std::nan("");
        frames_stored += static_cast<int>(frames.positions.size());
        for (std::size_t f = 0; f < frames.positions.size(); ++f) {
            if (frames.times[f] >= crystallised_at) continue;
            const auto& flat = frames.positions[f];
            std::vector<Point> points(flat.size() / 3);
            for (std::size_t i = 0; i < points.size(); ++i) points[i] = {flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]};
            const Box box{L, frames.offsets[f]};
            global.push_back(steinhardt_q6(points, box, cutoff));
            crystal.push_back(common::solid_fraction(flat, box, {.cutoff = cutoff}));
            for (int p = 0; p < 2; ++p)
                for (const double c : centres) {
                    const PlanarOrder o = planar_q6(points, box, planes[p], c, thickness);
                    if (o.bonds < 2) continue;
                    q6_samples[p].push_back(o.q6);
                    psi6_samples[p].push_back(o.psi6_squared);
                    bond_samples[p].push_back(o.bonds);
                    // As many random points as the slab holds spheres.
                    const int count = o.points;
                    std::vector<double> u(count), v(count);
                    for (int k = 0; k < count; ++k) {
                        u[k] = gsl_rng_uniform(rng) * L;
                        v[k] = gsl_rng_uniform(rng) * L;
                    }
                    const PlanarOrder r = plane_order(u, v, L, 0.0);
                    random_q6[p].push_back(r.q6);
                    random_psi6[p].push_back(r.psi6_squared);
                }
            const std::vector<double> profile = density_profile(points, L, profile_bin);
            if (profile_sum.empty()) profile_sum.assign(profile.size(), 0.0), profile_square.assign(profile.size(), 0.0);
            for (std::size_t k = 0; k < std::min(profile.size(), profile_sum.size()); ++k) {
                profile_sum[k] += profile[k];
                profile_square[k] += profile[k] * profile[k];
            }
            if (gr) {  // the slabs' g(r), O(n^2) a slab: only when asked for
                const auto a = planar_pair_correlation(points, box, "xz", centres, thickness, bin, bins);
                const auto b = planar_pair_correlation(points, box, "xy", centres, thickness, bin, bins);
                for (int k = 0; k < bins; ++k) {
                    g_xz[k] += a[k];
                    g_xy[k] += b[k];
                }
            }
            ++frames_seen;
        }
    }
    gsl_rng_free(rng);
    if (frames_seen == 0)
        throw InputError(paths.front() + (fluid_only ? ": no snapshot before the run crystallised" : ": no snapshots"));
    // Layering: the bin of ρ(y) that stands most errors above the mean density (errors from the
    // scatter over snapshots), its height ρ/ρ̄ − 1 and where it is.
    double peak = std::nan(""), peak_err = std::nan(""), peak_y = std::nan(""), peak_sigmas = std::nan("");
    if (frames_seen >= 2) {
        double mean_density = 0.0;
        for (const double s : profile_sum) mean_density += s / frames_seen / static_cast<double>(profile_sum.size());
        const double width = box_length / static_cast<double>(profile_sum.size());
        for (std::size_t k = 0; k < profile_sum.size(); ++k) {
            const double m = profile_sum[k] / frames_seen;
            const double var = std::max(0.0, (profile_square[k] / frames_seen - m * m) * frames_seen / (frames_seen - 1.0));
            const double err = std::sqrt(var / frames_seen) / mean_density;
            const double height = m / mean_density - 1.0;
            const double sigmas = err > 0 ? height / err : 0.0;
            if (!(sigmas <= peak_sigmas)) {
                peak = height;
                peak_err = err;
                peak_y = (k + 0.5) * width;
                peak_sigmas = sigmas;
            }
        }
    }
    auto mean_error = [](const std::vector<double>& v) {
        double m = 0.0, s = 0.0;
        for (const double x : v) m += x / static_cast<double>(v.size());
        for (const double x : v) s += (x - m) * (x - m);
        return std::pair{m, v.size() > 1 ? std::sqrt(s / static_cast<double>(v.size() - 1) / v.size()) : std::nan("")};
    };
    const auto [q6_global, q6_global_err] = mean_error(global);
    const auto [fraction, fraction_err] = mean_error(crystal);
    table.notes = {command,
                   "planar q6 = |sum over bonds of exp(6 i theta)| / B in slabs 1 d thick (x-z: slabs in y; x-y: "
                   "slabs in z), the B bonds the edges of the periodic 2D Delaunay triangulation (Qhull), Lees-Edwards "
                   "image across y; psi6_squared = (|sum|^2 - B) / (B (B - 1)), free of the 1/B noise term; mean and "
                   "error over slabs and snapshots; _random: the same on the slabs' points placed uniformly at random "
                   "(the measured floor)",
                   "layering: the 0.05 d bin of rho(y) standing most errors above the mean density: height rho/mean - 1 "
                   "(layering_peak), its error over snapshots, its y and the height in errors",
                   "global Steinhardt Q6 (bonds below 1.4 d) = " + format_number(q6_global) + " +- " +
                       format_number(q6_global_err) + " over " + std::to_string(frames_seen) + " snapshots",
                   "crystal-like fraction (ten Wolde-Frenkel: q6.q6 > 0.7 on >= 7 bonds) = " + format_number(fraction) +
                       " +- " + format_number(fraction_err)};
    for (const std::string& path : paths) table.notes.push_back("input: " + std::filesystem::path(path).filename().string());
    if (fluid_only)
        table.notes.push_back("fluid snapshots only: those taken before their run's crystallised_at; used " +
                              std::to_string(frames_seen) + " of " + std::to_string(frames_stored));
    for (int p = 0; p < 2; ++p) {
        const auto [q, q_err] = mean_error(q6_samples[p]);
        const auto [bonds, bonds_err] = mean_error(bond_samples[p]);
        const auto [psi6, psi6_err] = mean_error(psi6_samples[p]);
        const auto [q_random, q_random_err] = mean_error(random_q6[p]);
        const auto [psi6_random, psi6_random_err] = mean_error(random_psi6[p]);
        (void)bonds_err;
        (void)q_random_err;
        table.row_labels.push_back(planes[p]);
        table.rows.push_back({q, q_err, q_random, psi6, psi6_err, psi6_random, psi6_random_err, bonds,
                              static_cast<double>(q6_samples[p].size()), peak, peak_err, peak_y, peak_sigmas});
    }
    if (gr) {
        gr->notes = {command, "2D pair correlation g(r) within the same slabs, normalised by an ideal 2D gas of the "
                              "slab's density; its first minimum justifies the 1.4 d bond cut-off"};
        gr->columns = {{"r", "d"}, {"g_xz", "1"}, {"g_xy", "1"}};
        for (int k = 0; k < bins; ++k)
            gr->rows.push_back({(k + 0.5) * bin, g_xz[k] / frames_seen, g_xy[k] / frames_seen});
    }
    return table;
}

}  // namespace analysis
