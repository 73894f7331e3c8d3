#include "blocks.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "crystallisation.hpp"

namespace analysis {

std::vector<bool> fluid_blocks(const RunData& run, int blocks, double crystallised_at) {
    const std::vector<double>& ends = run.totals.block_end_time;
    if (static_cast<int>(ends.size()) != blocks)
        throw InputError(run.path + ": /results/solid_fraction_block holds " + std::to_string(ends.size()) +
                         " block ends for " + std::to_string(blocks) +
                         " blocks; a fluid-only pool needs them (a run file of an engine before the watch?)");
    std::vector<bool> keep(blocks);
    for (int b = 0; b < blocks; ++b) keep[b] = !(ends[b] >= crystallised_at);  // NaN: never crystallised
    return keep;
}

PooledBlocks pool(const std::vector<RunData>& runs, bool vacf, const PoolOptions& options) {
    if (runs.empty()) throw InputError("no run files given");
    PooledBlocks out;
    const RunData& first = runs.front();
    const Correlations& c0 = vacf ? first.vacf : first.msd;
    out.components = c0.components;
    out.lag = c0.lag;
    out.particles = static_cast<double>(first.state.particles);
    const std::size_t per_block = c0.lag.size();
    const std::size_t sums_per_block = per_block * static_cast<std::size_t>(c0.components);
    for (const RunData& run : runs) {
        const Correlations& c = vacf ? run.vacf : run.msd;
        const StatePoint& s = run.state;
        const std::string difference = state_point_difference(s, first.state);
        if (!difference.empty())
            throw InputError(run.path + ": another state point than " + first.path + " (" + difference +
                             "; runs are pooled per state point)");
        if (c.lag != c0.lag) throw InputError(run.path + ": another lag grid than " + first.path);
        const std::vector<bool> keep = options.fluid_only
                                         ? fluid_blocks(run, c.blocks, crystallisation(solid_fraction_series(run)).crystallised_at)
                                         : std::vector<bool>(c.blocks, true);
        PooledBlocks::Kept kept{std::filesystem::path(run.path).filename().string(), 0, c.blocks};
        for (int b = 0; b < c.blocks; ++b) {
            if (!keep[b]) continue;
            out.sum.insert(out.sum.end(), c.sum.begin() + static_cast<std::ptrdiff_t>(b * sums_per_block),
                           c.sum.begin() + static_cast<std::ptrdiff_t>((b + 1) * sums_per_block));
            for (std::size_t k = 0; k < per_block; ++k) out.origins.push_back(static_cast<double>(c.origins[b * per_block + k]));
            out.group.push_back(options.jackknife_runs ? out.groups : out.blocks);
            ++out.blocks;
            ++kept.kept;
            if (!options.jackknife_runs) ++out.groups;
        }
        if (options.jackknife_runs && kept.kept > 0) ++out.groups;
        out.kept.push_back(kept);
    }
    if (out.blocks == 0)
        throw InputError(first.path + (runs.size() > 1 ? " and the other inputs" : std::string()) +
                         ": no production block ends before the run crystallised, so a fluid-only pool has no data");
    if (options.jackknife_runs && out.groups < 2)
        throw InputError(first.path + (runs.size() > 1 ? " and the other inputs" : std::string()) + ": " +
                         std::to_string(out.groups) + " run(s) with blocks; errors across runs need at least two");
    return out;
}

std::vector<double> block_means(const PooledBlocks& pooled, int left_out) {
    const std::size_t lags = pooled.lags(), comps = static_cast<std::size_t>(pooled.components);
    std::vector<double> sum(lags * comps, 0.0), origins(lags, 0.0);
    for (int b = 0; b < pooled.blocks; ++b) {
        if (left_out >= 0 && pooled.group[b] == left_out) continue;
        for (std::size_t k = 0; k < lags; ++k) {
            origins[k] += pooled.origins[b * lags + k];
            for (std::size_t c = 0; c < comps; ++c) sum[k * comps + c] += pooled.sum[(b * lags + k) * comps + c];
        }
    }
    for (std::size_t k = 0; k < lags; ++k)
        for (std::size_t c = 0; c < comps; ++c)
            sum[k * comps + c] = origins[k] > 0 ? sum[k * comps + c] / (pooled.particles * origins[k]) : std::nan("");
    return sum;
}

Jackknife::Jackknife(const PooledBlocks& pooled) : all_(block_means(pooled, -1)) {
    if (pooled.groups >= 2)
        for (int g = 0; g < pooled.groups; ++g) partial_.push_back(block_means(pooled, g));
}

double jackknife_error(const std::vector<double>& replicates) {
    const int n = static_cast<int>(replicates.size());
    if (n < 2) return std::nan("");
    double mean = 0.0;
    for (const double p : replicates) mean += p / n;
    double var = 0.0;
    for (const double p : replicates) var += (p - mean) * (p - mean);
    return std::sqrt(var * (n - 1) / n);
}

Estimate Jackknife::estimate(const std::function<double(const std::vector<double>&)>& f) const {
    return {f(all_), jackknife_error(replicates(f))};
}

std::vector<double> Jackknife::replicates(const std::function<double(const std::vector<double>&)>& f) const {
    std::vector<double> out;
    out.reserve(partial_.size());
    for (const auto& partial : partial_) out.push_back(f(partial));
    return out;
}

std::vector<std::size_t> complete_lags(const PooledBlocks& pooled) {
    std::vector<std::size_t> out;
    std::vector<double> per_group(pooled.groups);
    for (std::size_t k = 0; k < pooled.lags(); ++k) {
        std::fill(per_group.begin(), per_group.end(), 0.0);
        for (int b = 0; b < pooled.blocks; ++b) per_group[pooled.group[b]] += pooled.origins[b * pooled.lags() + k];
        if (std::all_of(per_group.begin(), per_group.end(), [](double o) { return o > 0; })) out.push_back(k);
    }
    return out;
}

}  // namespace analysis
