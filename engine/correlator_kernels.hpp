#pragma once
// The correlator's inner sums (correlator_kernels.cpp), compiled once per instruction set and
// picked at run time by correlator_kernels(). Every version does the same operations in the same
// order, and each product is fused with its addition by an exactly rounded fma, so all of them
// give the same bits.
#include <cstddef>

namespace edmd::kernels {

constexpr std::size_t lanes = 16;

// Lags summed in one pass over a tile's spheres (their partial sums, 12 kB, and one 16-sphere chunk
// of every sample they read stay in the first-level cache).
constexpr std::size_t group = 16;

// One lag's run of pairs in a batch: `count` pairs from `first`, `lag` samples apart (level 0).
struct LagRun {
    std::size_t first, count, lag;
};

// Level 0, up to `group` lags: for sample t, now[2t] and now[2t + 1] point at its columns (Δu and D,
// each three columns `stride` apart). Adds, for each run k, to out[12k .. 12k + 8] the sums over its
// pairs (t, t - lag) of Δu_a(t) Δu_b(t - lag) and to out[12k + 9 .. 12k + 11] those of
// (D_a(t) - D_a(t - lag))², over spheres begin..end (multiples of `lanes`).
using SampledSum = void (*)(const float* const* now, const LagRun* runs, std::size_t run_count, std::size_t stride,
                            std::size_t begin, std::size_t end, double* out);
// Level l > 0, up to `group` lags: term t is terms[4t .. 4t + 3], the D columns of (s, s - W, s - jW,
// s - (j + 1)W). Adds the products of the window displacements a = D(s) - D(s - W),
// b = D(s - jW) - D(s - (j + 1)W) and the squares of D(s) - D(s - jW), over each run's terms.
using WindowedSum = void (*)(const float* const* terms, const LagRun* runs, std::size_t run_count, std::size_t stride,
                             std::size_t begin, std::size_t end, double* out);

struct Kernels {
    SampledSum sampled;
    WindowedSum windowed;
    const char* instruction_set;
};

// The fastest version this processor runs (AVX-512, AVX2 with FMA, or portable C++).
const Kernels& correlator_kernels();
// Every version this processor can run, fastest first (for the test that they agree bit for bit).
int runnable_kernels(const Kernels** out, int capacity);

}  // namespace edmd::kernels
