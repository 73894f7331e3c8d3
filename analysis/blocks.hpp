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

// How the runs of one state point are pooled.
struct PoolOptions {
    // Only the fluid's blocks: a production block that ends at or after its run's crystallised_at
    // (the first crystallisation-watch record above the threshold, crystallisation.hpp) is dropped.
    // Each block holds the pairs whose later sample lies in it, so a kept block saw only the fluid.
    bool fluid_only = false;
    // The jackknife leaves out one run at a time (errors across independent replicas) instead of
    // one block at a time.
    bool jackknife_runs = false;
};

// Block sums of one kind of correlation, pooled over runs.
struct PooledBlocks {
    int blocks = 0, components = 0;
    std::vector<double> lag;
    std::vector<double> sum;      // [block][lag][component]
    std::vector<double> origins;  // [block][lag]
    std::vector<int> group;       // [block]: what the jackknife leaves out with it (its index, or its run's)
    int groups = 0;
    double particles = 0.0;
    // Per input: the file name, its blocks kept and its blocks in all (for the table's notes).
    struct Kept {
        std::string run;
        int kept = 0, blocks = 0;
    };
    std::vector<Kept> kept;
    std::size_t lags() const { return lag.size(); }
};

// Throws InputError naming the file when the runs do not share the state point and lag grid, when
// a run lacks the block records fluid_only needs, or when no block is left.
PooledBlocks pool(const std::vector<RunData>& runs, bool vacf, const PoolOptions& options = {});

// The blocks a fluid-only pool keeps of one run: those ending before its crystallised_at (the
// watch's, crystallisation.hpp; NaN keeps every block).
std::vector<bool> fluid_blocks(const RunData& run, int blocks, double crystallised_at);

// The totals of every block outside jackknife group `left_out` (of all blocks when left_out < 0):
// per-lag means Σ sum / (particles × origins), indexed [lag][component].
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

// The lags at which every jackknife group has origins (so every leave-one-out estimate exists).
std::vector<std::size_t> complete_lags(const PooledBlocks& pooled);

}  // namespace analysis
