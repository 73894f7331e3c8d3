// The order table: planar q6, ψ6² and layering over slabs and snapshots (`edstat q6`), and the slabs' g(r).
#include "order_table.hpp"

#include <gsl/gsl_rng.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "crystallisation.hpp"
#include "order.hpp"
#include "run_data.hpp"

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
