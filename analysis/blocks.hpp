// Error bars from production blocks. The blocks of several runs of one state point (independent
// seeds) are pooled as independent samples: their sums are combined, never their series
// concatenated. Errors come from the delete-one-block jackknife, which also handles ratios such as
// ψ(t) = C(t)/C(0) (Efron & Stein 1981).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "run_data.hpp"

namespace analysis {

struct Estimate {
    double value = 0.0, error = 0.0;
};

// Block sums of one kind of correlation, pooled over runs.
struct PooledBlocks {
    int blocks = 0, components = 0;
    std::vector<double> lag;
    std::vector<double> sum;      // [block][lag][component]
    std::vector<double> origins;  // [block][lag]
    double particles = 0.0;
    std::size_t lags() const { return lag.size(); }
};

// Throws InputError naming the file when the runs do not share the state point and lag grid.
PooledBlocks pool(const std::vector<RunData>& runs, bool vacf);

// The totals of every block but `left_out` (or of all blocks when left_out < 0): per-lag means
// Σ sum / (particles × origins), indexed [lag][component].
std::vector<double> block_means(const PooledBlocks& pooled, int left_out);

// The jackknife standard error of an estimate from its B leave-one-out values:
// sqrt((B − 1)/B Σ (p_b − p̄)²); nan for fewer than two.
double jackknife_error(const std::vector<double>& replicates);

// The per-lag means of all blocks and of each leave-one-out set, computed once per table.
class Jackknife {
public:
    explicit Jackknife(const PooledBlocks& pooled);
    // f maps per-lag means to one number: f(all blocks) with its jackknife standard error.
    Estimate estimate(const std::function<double(const std::vector<double>&)>& f) const;
    // f of each leave-one-out set (empty with fewer than two blocks): the replicates a later step
    // (a fit) refits to get its own jackknife error.
    std::vector<double> replicates(const std::function<double(const std::vector<double>&)>& f) const;
    int count() const { return static_cast<int>(partial_.size()); }

private:
    std::vector<double> all_;
    std::vector<std::vector<double>> partial_;
};

// The lags at which every block has origins (so every leave-one-out estimate exists).
std::vector<std::size_t> complete_lags(const PooledBlocks& pooled);

}  // namespace analysis
