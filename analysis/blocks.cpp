#include "blocks.hpp"

#include <cmath>

namespace analysis {

PooledBlocks pool(const std::vector<RunData>& runs, bool vacf) {
    if (runs.empty()) throw InputError("no run files given");
    PooledBlocks out;
    const RunData& first = runs.front();
    const Correlations& c0 = vacf ? first.vacf : first.msd;
    out.components = c0.components;
    out.lag = c0.lag;
    out.particles = static_cast<double>(first.state.particles);
    for (const RunData& run : runs) {
        const Correlations& c = vacf ? run.vacf : run.msd;
        const StatePoint& s = run.state;
        const std::string difference = state_point_difference(s, first.state);
        if (!difference.empty())
            throw InputError(run.path + ": another state point than " + first.path + " (" + difference +
                             "; runs are pooled per state point)");
        if (c.lag != c0.lag) throw InputError(run.path + ": another lag grid than " + first.path);
        out.blocks += c.blocks;
        out.sum.insert(out.sum.end(), c.sum.begin(), c.sum.end());
        for (const auto o : c.origins) out.origins.push_back(static_cast<double>(o));
    }
    return out;
}

std::vector<double> block_means(const PooledBlocks& pooled, int left_out) {
    const std::size_t lags = pooled.lags(), comps = static_cast<std::size_t>(pooled.components);
    std::vector<double> sum(lags * comps, 0.0), origins(lags, 0.0);
    for (int b = 0; b < pooled.blocks; ++b) {
        if (b == left_out) continue;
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
    if (pooled.blocks >= 2)
        for (int b = 0; b < pooled.blocks; ++b) partial_.push_back(block_means(pooled, b));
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
    for (std::size_t k = 0; k < pooled.lags(); ++k) {
        bool all = true;
        for (int b = 0; b < pooled.blocks; ++b) all = all && pooled.origins[b * pooled.lags() + k] > 0;
        if (all) out.push_back(k);
    }
    return out;
}

}  // namespace analysis
