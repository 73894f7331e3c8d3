// The correlator's inner sums, one source compiled three times (engine/CMakeLists.txt): with
// -mavx512f, with -mavx2 -mfma, and for the baseline, each into its own namespace KERNEL_ISA. Only
// raw pointers and intrinsics here: an inline library function instantiated in this file would be
// compiled for its instruction set and could be picked by the linker for every other file.
#include "correlator_kernels.hpp"

#if defined(__AVX512F__) || defined(__FMA__)
#include <immintrin.h>
#else
#include <cmath>
#endif

namespace edmd::kernels::KERNEL_ISA {
namespace {

// Sixteen lanes of single precision as one value (GCC's vector extension), lane by lane.
typedef float Lanes __attribute__((vector_size(lanes * sizeof(float))));
typedef double HalfLanes __attribute__((vector_size(lanes / 2 * sizeof(double))));
typedef double Quarter __attribute__((vector_size(lanes / 4 * sizeof(double))));
typedef double Eighth __attribute__((vector_size(lanes / 8 * sizeof(double))));

// Sixteen floats from a column (64-byte aligned: the columns are whole lanes of an aligned array).
#define LOAD_LANES(column, at) (*reinterpret_cast<const Lanes*>((column) + (at)))

// acc = a b + acc in every lane, rounded once (IEEE fma): the same bits on every path. (By
// reference: a 64-byte vector returned by value has an ABI that depends on the target.)
inline void fuse(Lanes& acc, const Lanes& a, const Lanes& b) {
#if defined(__AVX512F__)
    acc = reinterpret_cast<Lanes>(_mm512_fmadd_ps(reinterpret_cast<__m512>(a), reinterpret_cast<__m512>(b),
                                                  reinterpret_cast<__m512>(acc)));
#elif defined(__FMA__)
    typedef float Half __attribute__((vector_size(lanes / 2 * sizeof(float))));
    Half ah[2], bh[2], ch[2];
    __builtin_memcpy(ah, &a, sizeof a);
    __builtin_memcpy(bh, &b, sizeof b);
    __builtin_memcpy(ch, &acc, sizeof acc);
    for (int h = 0; h < 2; ++h)
        ch[h] = reinterpret_cast<Half>(_mm256_fmadd_ps(reinterpret_cast<__m256>(ah[h]), reinterpret_cast<__m256>(bh[h]),
                                                       reinterpret_cast<__m256>(ch[h])));
    __builtin_memcpy(&acc, ch, sizeof acc);
#else
    for (std::size_t l = 0; l < lanes; ++l) acc[l] = std::fma(a[l], b[l], acc[l]);
#endif
}

// Adds the double sum of the 16 lanes of each of the 12 partial sums to out, in a fixed tree
// (lane l with l + 8, then with l + 4, l + 2, l + 1).
void add_lanes(const Lanes (&partial)[12], double* out) {
    for (int c = 0; c < 12; ++c) {
        typedef float Half __attribute__((vector_size(lanes / 2 * sizeof(float))));
        Half low, high;
        __builtin_memcpy(&low, &partial[c], sizeof low);
        __builtin_memcpy(&high, reinterpret_cast<const char*>(&partial[c]) + sizeof low, sizeof high);
        const HalfLanes eight = __builtin_convertvector(low, HalfLanes) + __builtin_convertvector(high, HalfLanes);
        const Quarter four = Quarter{eight[0], eight[1], eight[2], eight[3]} + Quarter{eight[4], eight[5], eight[6], eight[7]};
        const Eighth two = Eighth{four[0], four[1]} + Eighth{four[2], four[3]};
        out[c] += two[0] + two[1];
    }
}

// The nine products a_p b_q and the three squares of d, each fused into its partial sum.
inline void add_term(Lanes (&partial)[12], const Lanes (&a)[3], const Lanes (&b)[3], const Lanes (&d)[3]) {
    for (int p = 0; p < 3; ++p)
        for (int q = 0; q < 3; ++q) fuse(partial[3 * p + q], a[p], b[q]);
    for (int c = 0; c < 3; ++c) fuse(partial[9 + c], d[c], d[c]);
}

// Chunk by chunk of 16 spheres, lag by lag: a lag's 12 sums stay in registers over its pairs. A
// chunk reads one cache line from each of some 200 columns, too many streams for the hardware
// prefetcher once the rings outgrow the caches (N of some thousands), so `prefetch(i)` asks for
// the next chunk's lines while this one is summed.
template <typename Term, typename Prefetch>
void sum_runs(const LagRun* runs, std::size_t run_count, std::size_t begin, std::size_t end, double* out, Term term,
              Prefetch prefetch) {
    Lanes partial[group][12] = {};
    for (std::size_t i = begin; i < end; i += lanes) {
        prefetch(i + lanes);
        for (std::size_t k = 0; k < run_count; ++k) {
            Lanes sum[12];
            for (int c = 0; c < 12; ++c) sum[c] = partial[k][c];
            const LagRun run = runs[k];
            for (std::size_t t = run.first; t < run.first + run.count; ++t) term(sum, t, run.lag, i);
            for (int c = 0; c < 12; ++c) partial[k][c] = sum[c];
        }
    }
    for (std::size_t k = 0; k < run_count; ++k) add_lanes(partial[k], out + 12 * k);
}

void sum_sampled(const float* const* now, const LagRun* runs, std::size_t run_count, std::size_t stride,
                 std::size_t begin, std::size_t end, double* out) {
    // The samples the runs read, for the prefetch: from the oldest older one to the newest.
    std::size_t oldest = runs[0].first - runs[0].lag, newest = runs[0].first + runs[0].count;
    for (std::size_t k = 1; k < run_count; ++k) {
        oldest = runs[k].first - runs[k].lag < oldest ? runs[k].first - runs[k].lag : oldest;
        newest = runs[k].first + runs[k].count > newest ? runs[k].first + runs[k].count : newest;
    }
    sum_runs(runs, run_count, begin, end, out, [=](Lanes(&sum)[12], std::size_t t, std::size_t lag, std::size_t i) {
        const float* const u = now[2 * t];
        const float* const d = now[2 * t + 1];
        const float* const older_u = now[2 * (t - lag)];
        const float* const older_d = now[2 * (t - lag) + 1];
        Lanes a[3], b[3], dd[3];
        for (int c = 0; c < 3; ++c) {
            a[c] = LOAD_LANES(u + c * stride, i);
            b[c] = LOAD_LANES(older_u + c * stride, i);
            dd[c] = LOAD_LANES(d + c * stride, i) - LOAD_LANES(older_d + c * stride, i);
        }
        add_term(sum, a, b, dd);
    }, [=](std::size_t i) {
        for (std::size_t t = oldest; t < newest; ++t)
            for (int c = 0; c < 3; ++c) {
                __builtin_prefetch(now[2 * t] + c * stride + i);
                __builtin_prefetch(now[2 * t + 1] + c * stride + i);
            }
    });
}

void sum_windowed(const float* const* terms, const LagRun* runs, std::size_t run_count, std::size_t stride,
                  std::size_t begin, std::size_t end, double* out) {
    sum_runs(runs, run_count, begin, end, out, [=](Lanes(&sum)[12], std::size_t t, std::size_t, std::size_t i) {
        const float* const* p = terms + 4 * t;
        Lanes a[3], b[3], d[3];
        for (int c = 0; c < 3; ++c) {
            const Lanes now = LOAD_LANES(p[0] + c * stride, i), then = LOAD_LANES(p[2] + c * stride, i);
            a[c] = now - LOAD_LANES(p[1] + c * stride, i);
            b[c] = then - LOAD_LANES(p[3] + c * stride, i);
            d[c] = now - then;
        }
        add_term(sum, a, b, d);
    }, [=](std::size_t i) {
        for (std::size_t k = 0; k < run_count; ++k)
            for (std::size_t t = runs[k].first; t < runs[k].first + runs[k].count; ++t)
                for (int point = 0; point < 4; ++point)
                    for (int c = 0; c < 3; ++c) __builtin_prefetch(terms[4 * t + point] + c * stride + i);
    });
}

}  // namespace

#define KERNEL_STRINGIFY(x) #x
#define KERNEL_NAME(x) KERNEL_STRINGIFY(x)
extern const Kernels kernels = {sum_sampled, sum_windowed, KERNEL_NAME(KERNEL_ISA)};

}  // namespace edmd::kernels::KERNEL_ISA
