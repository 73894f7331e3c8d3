// On-the-fly time correlations of per-particle signals sampled at a fixed interval δ:
//   vacf: Σ_particles Σ_origins Δu_a(t0 + τ) Δu_b(t0), all nine (a, b);
//   msd:  Σ_particles Σ_origins (D_a(t0 + τ) − D_a(t0))², a = x, y, z (D: affine-free displacement).
// Sums and origin counts are kept per production block and never normalised, so the analysis can
// form ψ_ij and error bars.
//
// One correlator serves both modes of [sample] correlator:
// - multiple-tau (Ramírez, Sukumaran, Vorselaars & Likhtman, J. Chem. Phys. 133, 154103 (2010)):
//   level 0 correlates lags 0 .. points − 1 samples, level l > 0 the lags j m^l for
//   j = points/m .. points − 1 (m = averaging), origins every m^l samples;
// - exact: one level, every lag 0 .. points − 1, every origin.
//
// What level l > 0 correlates, and why it is exact for the MSD:
// - the MSD pairs D at two sample times j m^l apart: positions decimated (taken every m^l-th
//   sample), never averaged. Averaging positions before differencing them, as a multiple-tau of
//   D itself would, biases the long-lag MSD: for pure diffusion its local slope saw-tooths between
//   0.86 and 1.04 across each level.
// - ψ keeps the multiple-tau smoothing: Δu averaged over windows of m^l δ. That average is
//   (D(t + m^l δ) − D(t)) / (m^l δ), because dD/dt = Δu along a trajectory, so the upper levels
//   store D alone and the window averages are exact time averages (the old mean of m^l samples
//   was their Riemann sum). Level 0 stores Δu as sampled.
//
// Memory: a sample of D at time s δ belongs to the highest level whose grid holds it (s a
// multiple of m^l and not of m^(l+1)), and each level keeps only the values its lags and those of
// the levels below still need, so the levels share their values: about (points + 1)(1 − 1/m)
// values of D per level, points − 1 + batch values of Δu at level 0, all in single precision (in
// the background one batch more of both, below).
// At the paper's 16 points, m = 2 and batch 16: 372 B of Δu per sphere, 192, 144, 120 B for
// levels 0-2, then 108 B per level (2.05 kB at 14 levels; see stored_bytes()). A level's ring is
// made when its first value arrives.
//
// Speed: samples are summed in batches of `batch` (and at every change of block), sphere tile by
// sphere tile, so that the rings of a tile stay in cache while every lag of every sample of the
// batch is summed; the products are summed in single precision in 16 fixed lanes over a tile and a
// batch (at most 16 × 16 terms a lane), then added into the double sums. The lanes are written out,
// so every vector width gives the same bits; the cadence is fixed by the sample count and the
// blocks, so a resumed run gives the bits of an uninterrupted one.
//
// In the background (shape.summing): a full batch is summed on a helper thread while the caller
// samples the next one. The rings keep one batch more, so that the samples written meanwhile never
// reach the slots the sums read; the sums are the same operations in the same order, so the bits
// are those of summing in the foreground. The caller's core no longer waits for the sums: what
// they cost moves to a second core, it does not shrink.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "background_task.hpp"
#include "checkpoint.hpp"
#include "correlator_kernels.hpp"
#include "huge_pages.hpp"
#include "vec3.hpp"

namespace edmd {

struct CorrelationSums {
    std::vector<std::int64_t> lag_steps;  // lag in sample intervals, ascending
    int blocks = 0;
    std::vector<double> vacf;             // [block][lag][9]  row-major (a, b)
    std::vector<double> msd;              // [block][lag][3]
    std::vector<std::int64_t> origins;    // [block][lag]     number of (origin, lag) pairs summed

    void resize(int block_count);
    template <typename Archive, typename Self>
    static void transfer(Archive& archive, Self& self) {
        archive.io(self.lag_steps);
        archive.io(self.blocks);
        archive.io(self.vacf);
        archive.io(self.msd);
        archive.io(self.origins);
    }
    std::size_t lags() const { return lag_steps.size(); }
};

// Where one sample goes: three columns of Δu and three of D − D(first sample), one float per
// particle in id order.
struct SampleSlot {
    float* velocity[3];
    float* displacement[3];
};

// Where each batch is summed: at once; on a helper thread while the caller samples the next batch;
// or, for tests, deferred to when the next batch is handed over (background_task.hpp).
enum class Summing { now, background, deferred };

struct CorrelatorShape {
    int levels = 20, points = 16, averaging = 2;
    int batch = 16;           // samples summed together (a power of two is not required)
    double interval = 0.005;  // δ, the time between samples: the window averages divide by it
    Summing summing = Summing::now;  // background, deferred: the same bits, one batch more of rings
};

class Correlator {
public:
    Correlator(int particles, const CorrelatorShape& shape, int blocks);
    // Neither copied nor moved: a batch being summed in the background holds `this`.
    Correlator(const Correlator&) = delete;
    Correlator& operator=(const Correlator&) = delete;
    // The exact mode's shape: every lag 0 .. lags − 1 at every origin, one level of `lags` points.
    static CorrelatorShape exact_shape(int lags, double interval, Summing summing = Summing::now);

    // The next sample, written in two steps so that the sampler writes straight into the rings:
    // the first sample's D is the reference (set_reference, once, before its slot is asked for);
    // then slot() gives the columns and commit(block) counts them in production block `block`.
    bool needs_reference() const { return reference_.empty(); }
    void set_reference(std::vector<Vec3> displacement);
    const std::vector<Vec3>& reference() const { return reference_; }
    SampleSlot slot();
    void commit(int block);
    // The same for a caller holding doubles (tests): D is taken less its first sample's.
    void add(const std::vector<Vec3>& velocity, const std::vector<Vec3>& displacement, int block);

    // Sums the samples still in the batch and returns the sums (call once the run has ended).
    const CorrelationSums& finish();
    std::int64_t samples() const { return samples_; }
    // The bytes the rings, the reference and the scratch hold now (the sums are apart).
    std::size_t stored_bytes() const;
    void save(StateWriter& out) const;
    void restore(StateReader& in);

private:
    struct Level {
        int slots = 0;                 // values of D this level keeps (a ring)
        std::int64_t scale = 1;        // m^l: samples between its values
        int first_lag = 0;             // index into lag_steps of its first lag
        LargeArray<float> values;      // [slot][axis][stride], empty until the level is reached
    };
    template <typename Archive, typename Self>
    static void transfer(Archive& archive, Self& self);
    int level_of(std::int64_t sample) const;
    std::pair<int, std::size_t> place_of(std::int64_t sample) const;
    const float* displacement(std::int64_t sample) const;  // the D columns of a stored sample
    float* displacement_slot(std::int64_t sample);
    const float* velocity(std::int64_t sample) const;
    // Hands the samples not yet summed to sum_range, on the helper thread when there is one.
    void sum_batch();
    // Adds the pairs whose newer sample is in [first, end) to block `block`'s sums. Reads only the
    // rings' slots of samples before `end`, the shape and the scratch below, and writes only the
    // sums and the scratch: that is what lets it run beside the sampling of the next batch.
    void sum_range(std::int64_t first, std::int64_t end, int block);
    void wait_for_sums() const {
        if (helper_) helper_->wait();
    }

    int particles_;
    std::size_t stride_;  // particles rounded up to whole lanes; the padding stays zero
    CorrelatorShape shape_;
    std::vector<Level> levels_;
    int velocity_slots_;
    LargeArray<float> velocity_;  // Δu ring of level 0: [slot][axis][stride]
    LargeArray<float> origin_;    // D of the first sample: zero by construction
    std::vector<Vec3> reference_;
    std::int64_t samples_ = 0;    // committed
    std::int64_t summed_ = 0;     // samples whose pairs are in the sums (the rest wait in the batch)
    int batch_block_ = 0;
    CorrelationSums sums_;
    // Scratch of sum_range: the terms of every lag the batch adds to, in one list.
    struct LagTerms {
        int index;          // into lag_steps
        bool windowed;      // level > 0
        double scale;       // multiplies the vacf sums: 1/(W δ)² for the window displacements
    };
    // Where three columns start (each `stride_` floats): level 0, two per sample the batch reaches,
    // from the oldest (its Δu, its D); above, four per term (D at s, s - W, s - jW, s - (j + 1)W).
    std::vector<const float*> columns_;
    std::vector<const float*> terms_;
    std::vector<const float*> grid_;  // one level's D columns, on its grid
    // Every lag the batch adds to, level 0 first: what it is, and its pairs as the kernels read them
    // (level 0: from the batch's first sample in columns_, `lag` back; above: from its first term).
    std::vector<LagTerms> lags_;
    std::vector<kernels::LagRun> runs_;
    void add_lag(const LagTerms& lag, const kernels::LagRun& run);
    std::vector<double> tile_sums_;      // 12 per lag: one tile's sums
    std::unique_ptr<BackgroundTask> helper_;  // Summing::background and deferred only
};

}  // namespace edmd
