// The correlator on synthetic series:
// - both modes against a brute-force oracle that forms every pair the definition names (level 0:
//   samples j apart; level l > 0: decimated D j m^l apart, and window displacements of D over m^l
//   samples for ψ), for several batch sizes, averagings and block changes;
// - an unbiased MSD at every lag: a walk whose every MSD estimate is exactly 2Dt gives a local
//   slope of 1 at every lag, in both modes (the old multiple-tau of averaged positions does not);
// - the lag grid, the memory, and a checkpoint mid-batch giving the uninterrupted bits;
// - summing in the background (or deferred, its worst case) giving the bits of summing at once.
#include <gtest/gtest.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <bit>
#include <cmath>
#include <cstdio>
#include <string>

#include "correlator.hpp"
#include "huge_pages.hpp"

using edmd::Vec3;

namespace {

struct Series {
    std::vector<std::vector<Vec3>> velocity, displacement;  // [sample][particle]
};

// An AR(1) velocity (correlated in time) and its running sum times δ as the displacement: then the
// window displacement over W samples is δ times the sum of the W velocities, as in a trajectory.
Series make_series(int particles, int samples, unsigned seed, double interval) {
    gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, seed);
    Series s;
    std::vector<Vec3> v(particles), d(particles);
    for (int i = 0; i < particles; ++i) d[i] = {gsl_ran_gaussian(rng, 30.0), gsl_ran_gaussian(rng, 30.0), 0.0};
    for (int t = 0; t < samples; ++t) {
        for (int i = 0; i < particles; ++i)
            v[i] = {0.9 * v[i].x + gsl_ran_gaussian(rng, 1.0), 0.8 * v[i].y + gsl_ran_gaussian(rng, 1.0),
                    0.7 * v[i].z + gsl_ran_gaussian(rng, 1.0) + 0.1 * v[i].x};
        s.velocity.push_back(v);
        s.displacement.push_back(d);
        for (int i = 0; i < particles; ++i) d[i] += interval * v[i];
    }
    gsl_rng_free(rng);
    return s;
}

// The oracle: every pair the correlator's definition names, from the samples as it stores them
// (single precision; D less the first sample's), summed in double.
edmd::CorrelationSums brute_force(const Series& s, const edmd::CorrelatorShape& shape, int blocks,
                                  const std::vector<int>& block_of) {
    const std::size_t samples = s.velocity.size(), particles = s.velocity[0].size();
    auto u = [&](std::size_t t, std::size_t i, int a) { return double(float(s.velocity[t][i][a])); };
    auto d = [&](std::size_t t, std::size_t i, int a) {
        return double(float(s.displacement[t][i][a] - s.displacement[0][i][a]));
    };
    edmd::CorrelationSums sums;
    const int p = shape.points, m = shape.averaging;
    struct Lag {
        int level;
        std::int64_t j, w;
    };
    std::vector<Lag> lags;
    std::int64_t w = 1;
    for (int l = 0; l < shape.levels; ++l, w *= m)
        for (int j = l == 0 ? 0 : p / m; j < p; ++j) {
            lags.push_back({l, j, w});
            sums.lag_steps.push_back(j * w);
        }
    sums.resize(blocks);
    for (std::size_t k = 0; k < lags.size(); ++k) {
        const auto [level, j, width] = lags[k];
        for (std::size_t t = 0; t < samples; ++t) {
            const std::int64_t now = static_cast<std::int64_t>(t);
            if (now % width != 0 || now - (level == 0 ? j : (j + 1) * width) < 0) continue;
            const std::size_t at = static_cast<std::size_t>(block_of[t]) * lags.size() + k;
            ++sums.origins[at];
            const std::size_t o = static_cast<std::size_t>(now - j * width);
            const double scale = 1.0 / std::pow(width * shape.interval, 2);
            for (std::size_t i = 0; i < particles; ++i)
                for (int a = 0; a < 3; ++a) {
                    for (int b = 0; b < 3; ++b) {
                        const double x = level == 0 ? u(t, i, a) : (d(t, i, a) - d(t - width, i, a));
                        const double y = level == 0 ? u(o, i, b) : (d(o, i, b) - d(o - width, i, b));
                        sums.vacf[9 * at + 3 * a + b] += level == 0 ? x * y : x * y * scale;
                    }
                    const double dd = d(t, i, a) - d(o, i, a);
                    sums.msd[3 * at + a] += dd * dd;
                }
        }
    }
    return sums;
}

// The single-precision partial sums run over at most 16 × 16 terms a lane, so each sum is off by
// at most 256 · 2^-24 ≈ 1.5e-5 of the sum of its terms' magnitudes. For the vacf that is bounded
// (Cauchy–Schwarz; a window average's square is at most the average square) by the origins times
// sqrt(z_a z_b), z the lag-0 value per origin; for the MSD the terms are positive.
void expect_same_sums(const edmd::CorrelationSums& fast, const edmd::CorrelationSums& oracle, const char* what) {
    ASSERT_EQ(fast.lag_steps, oracle.lag_steps) << what;
    ASSERT_EQ(fast.origins, oracle.origins) << what;
    const std::size_t lags = oracle.lags();
    for (int b = 0; b < oracle.blocks; ++b) {
        const std::size_t zero = static_cast<std::size_t>(b) * lags;
        double z[3];
        for (int a = 0; a < 3; ++a) z[a] = oracle.vacf[9 * zero + 4 * a] / static_cast<double>(oracle.origins[zero]);
        for (std::size_t k = 0; k < lags; ++k) {
            const std::size_t at = zero + k;
            const double origins = static_cast<double>(oracle.origins[at]);
            for (int c = 0; c < 9; ++c)
                ASSERT_NEAR(fast.vacf[9 * at + c], oracle.vacf[9 * at + c], 2e-5 * origins * std::sqrt(z[c / 3] * z[c % 3]))
                    << what << ": block " << b << " lag " << oracle.lag_steps[k] << " vacf " << c;
            for (int c = 0; c < 3; ++c)
                ASSERT_NEAR(fast.msd[3 * at + c], oracle.msd[3 * at + c], 2e-5 * oracle.msd[3 * at + c])
                    << what << ": block " << b << " lag " << oracle.lag_steps[k] << " msd " << c;
        }
    }
}

// Shapes for the comparisons below: both modes, batches of 1 to 40, averagings 2 to 4, block changes.
struct Case {
    const char* name;
    int particles, samples, levels, points, averaging, batch, blocks;
};
const Case cases[] = {{"exact", 7, 300, 1, 40, 2, 16, 3},           {"exact, batch 1", 19, 200, 1, 25, 2, 1, 2},
                      {"multitau m=2", 21, 1500, 6, 16, 2, 16, 3},  {"multitau m=2, batch 5", 5, 1100, 7, 8, 2, 5, 4},
                      {"multitau m=4", 9, 1400, 4, 16, 4, 16, 2},   {"multitau m=3, batch 40", 3, 900, 5, 6, 3, 40, 3},
                      {"multitau, 300 spheres", 300, 700, 5, 16, 2, 16, 2}};

}  // namespace

// Both modes against the oracle. Summed in the background (a helper thread) or deferred (each batch
// summed only once the next has been written, the latest a helper could finish it), the sums are
// those summed at once, bit for bit: the rings' extra batch keeps what the caller writes meanwhile
// off the slots being summed. With too little room the deferred sums read the next batch's samples.
TEST(Correlator, BothModesEqualTheBruteForcePairsAndSummingInTheBackgroundChangesNoBit) {
    for (const Case& c : cases) {
        const double interval = 0.01;
        const Series s = make_series(c.particles, c.samples, 5 + c.particles, interval);
        edmd::CorrelatorShape shape{c.levels, c.points, c.averaging, c.batch, interval};
        edmd::Correlator now(c.particles, shape, c.blocks);
        shape.summing = edmd::Summing::background;
        edmd::Correlator background(c.particles, shape, c.blocks);
        shape.summing = edmd::Summing::deferred;
        edmd::Correlator deferred(c.particles, shape, c.blocks);
        std::vector<int> block_of(c.samples);
        for (int t = 0; t < c.samples; ++t) {
            block_of[t] = t * c.blocks / c.samples;
            for (edmd::Correlator* correlator : {&now, &background, &deferred})
                correlator->add(s.velocity[t], s.displacement[t], block_of[t]);
        }
        const edmd::CorrelationSums& expected = now.finish();
        expect_same_sums(expected, brute_force(s, shape, c.blocks, block_of), c.name);
        for (edmd::Correlator* other : {&background, &deferred}) {
            const edmd::CorrelationSums& got = other->finish();
            const char* mode = other == &background ? "background" : "deferred";
            EXPECT_EQ(got.origins, expected.origins) << c.name << ", " << mode;
            EXPECT_EQ(got.vacf, expected.vacf) << c.name << ", " << mode;
            EXPECT_EQ(got.msd, expected.msd) << c.name << ", " << mode;
        }
    }
}

// A job's exception reaches the caller at the next wait, and the task takes the next job.
TEST(BackgroundTask, RethrowsWhatAJobThrewAndGoesOn) {
    for (bool deferred : {false, true}) {
        edmd::BackgroundTask task(deferred);
        int done = 0;
        task.start([&] { ++done; });
        task.start([] { throw std::runtime_error("job failed"); });
        EXPECT_THROW(task.wait(), std::runtime_error);
        task.start([&] { done += 10; });
        task.wait();
        EXPECT_EQ(done, 11);
    }
}

// A walk whose MSD is exactly 2Dt for every origin: sphere i steps by h_i(s) = ±1 per component,
// with h the rows of a Sylvester–Hadamard matrix (h_i(s) = (−1)^popcount(i & s)). Distinct samples
// are orthogonal over the spheres, Σ_i h_i(s) h_i(s') = N δ_ss', so Σ_i (D_i(t + L) − D_i(t))² = N L
// for every t and L: an estimate that pairs positions exactly has no noise at all, and its local
// slope d ln MSD / d ln t is 1 to round-off at every lag. Averaged positions (the old upper levels)
// give Σ_i (Σ_s c_s h_i(s))² = N Σ c_s² with ramp weights c_s: slopes of 0.86 to 1.04 across each
// level. The velocity h is white: ψ is 1 at lag 0 and 0 exactly at every other lag and level.
TEST(Correlator, MsdOfAnExactlyDiffusiveWalkHasSlopeOneAtEveryLagInBothModes) {
    const int spheres = 2048, samples = 2048;
    std::vector<Vec3> u(spheres), d(spheres);
    std::vector<std::vector<double>> prefix(spheres, std::vector<double>(samples + 1, 0.0));  // Σ_{r<t} D_x(r)
    edmd::CorrelatorShape shape{8, 16, 2, 16, 1.0};
    edmd::Correlator multitau(spheres, shape, 1);
    edmd::Correlator exact(spheres, edmd::Correlator::exact_shape(300, 1.0), 1);
    for (int s = 0; s < samples; ++s) {
        for (int i = 0; i < spheres; ++i)
            for (int a = 0; a < 3; ++a)  // each component its own orthogonal design (rows i, samples s ^ a)
                u[i][a] = (std::popcount(static_cast<unsigned>(i & (s ^ (a << 9)))) % 2) ? -1.0 : 1.0;
        multitau.add(u, d, 0);
        exact.add(u, d, 0);
        for (int i = 0; i < spheres; ++i) {
            prefix[i][s + 1] = prefix[i][s] + d[i].x;
            d[i] += u[i];
        }
    }
    // The test's power: the old upper levels (D averaged over W = m^l samples, then differenced) on
    // the same walk. For Brownian motion E(ΔD²) = L − W/3, so the slope from lag 15 W (window W) to
    // 16 W (window 2W) is ln(15.33 / 14.67) / ln(16 / 15) ≈ 0.69; the Hadamard walk gives the
    // discrete version of that exactly.
    auto averaged_msd = [&](int window, int lag) {  // of D_x, per sphere, over origins every window
        double sum = 0.0;
        int origins = 0;
        for (int t = lag; t + window <= samples; t += window, ++origins)
            for (int i = 0; i < spheres; ++i) {
                const std::vector<double>& sums_of_d = prefix[i];
                const double now = (sums_of_d[t + window] - sums_of_d[t]) / window;
                const double then = (sums_of_d[t - lag + window] - sums_of_d[t - lag]) / window;
                sum += (now - then) * (now - then);
            }
        return sum / (static_cast<double>(origins) * spheres);
    };
    const double old_slope = std::log(averaged_msd(16, 8 * 16) / averaged_msd(8, 15 * 8)) / std::log(16.0 / 15.0);
    std::printf("averaged positions: slope %.3f from lag 120 (window 8) to 128 (window 16)\n", old_slope);
    EXPECT_LT(old_slope, 0.8) << "averaged positions must show their bias on this walk";
    for (const auto* sums : {&multitau.finish(), &exact.finish()}) {
        const bool is_exact = sums == &exact.finish();
        int slopes = 0;
        double previous_lag = 0, previous_msd = 0;
        for (std::size_t k = 0; k < sums->lags(); ++k) {
            if (sums->origins[k] == 0) continue;
            const double lag = static_cast<double>(sums->lag_steps[k]);
            const double norm = spheres * static_cast<double>(sums->origins[k]);
            const double zero = (sums->vacf[0] + sums->vacf[4] + sums->vacf[8]) / (spheres * double(sums->origins[0]));
            const double psi = (sums->vacf[9 * k] + sums->vacf[9 * k + 4] + sums->vacf[9 * k + 8]) / norm / zero;
            EXPECT_NEAR(psi, lag == 0 ? 1.0 : 0.0, 1e-6) << (is_exact ? "exact" : "multitau") << " lag " << lag;
            for (int a = 0; a < 3; ++a)
                EXPECT_NEAR(sums->msd[3 * k + a] / norm, lag, 1e-5 * lag)
                    << (is_exact ? "exact" : "multitau") << " lag " << lag << " axis " << a;
            const double msd = (sums->msd[3 * k] + sums->msd[3 * k + 1] + sums->msd[3 * k + 2]) / norm;
            if (previous_lag > 0) {
                const double slope = std::log(msd / previous_msd) / std::log(lag / previous_lag);
                EXPECT_NEAR(slope, 1.0, 0.01) << (is_exact ? "exact" : "multitau") << " lag " << lag;
                ++slopes;
            }
            if (lag > 0) {
                previous_lag = lag;
                previous_msd = msd;
            }
        }
        EXPECT_GT(slopes, is_exact ? 250 : 60);  // multitau: lags to 15 · 2^6 = 960 of 2048 samples
    }
}

TEST(Correlator, LagGridIsLogSpacedAndMemoryStopsGrowingOnceTheLevelsAreReached) {
    const int particles = 4;
    edmd::CorrelatorShape shape{6, 16, 2, 16, 0.01};
    edmd::Correlator correlator(particles, shape, 2);
    // Level 0: 0..15; level l > 0: j 2^l for j = 8..15.
    const auto& lags = correlator.finish().lag_steps;
    ASSERT_EQ(lags.size(), 16u + 5u * 8u);
    EXPECT_EQ(lags[15], 15);
    EXPECT_EQ(lags[16], 16);
    EXPECT_EQ(lags[24], 32);
    EXPECT_EQ(lags.back(), 15 * 32);
    for (std::size_t k = 1; k < lags.size(); ++k) EXPECT_GT(lags[k], lags[k - 1]);
    const Series s = make_series(particles, 20000, 9, 0.01);
    std::size_t after_short = 0, after_first = 0;
    for (int t = 0; t < 20000; ++t) {
        correlator.add(s.velocity[t], s.displacement[t], t < 10000 ? 0 : 1);
        if (t == 0) after_first = correlator.stored_bytes();
        if (t == 999) after_short = correlator.stored_bytes();
    }
    EXPECT_EQ(correlator.stored_bytes(), after_short) << "memory must not grow once every level is reached";
    EXPECT_LT(after_first, after_short) << "a level's ring is made when its first value arrives";
    // Lag 0 sees every sample once per particle: Σ u_x² over all samples (in single precision).
    double expected = 0.0;
    for (const auto& sample : s.velocity)
        for (const Vec3& v : sample) expected += double(float(v.x)) * double(float(v.x));
    const auto& sums = correlator.finish();
    EXPECT_NEAR(sums.vacf[0] + sums.vacf[9 * sums.lags()], expected, 1e-6 * expected);
    EXPECT_EQ(sums.origins[0] + sums.origins[sums.lags()], 20000);
}

// A checkpoint taken mid-batch restores the batch: the sums come out bit for bit as without it. So
// they do in the background and deferred (a batch in hand when the checkpoint is taken must be in
// it). A checkpoint of another shape is refused, and so is one of the other summing (its rings have
// another size): a run resumes with the --threads it started with.
TEST(Correlator, SaveAndRestoreMidBatchGiveTheUninterruptedBits) {
    const int particles = 33, samples = 3000, stop = 1237;
    const Series s = make_series(particles, samples, 21, 0.005);
    const edmd::CorrelatorShape shape{9, 16, 2, 16, 0.005};
    auto feed = [&](edmd::Correlator& correlator, int from, int to) {
        for (int t = from; t < to; ++t) correlator.add(s.velocity[t], s.displacement[t], t * 2 / samples);
    };
    edmd::Correlator whole(particles, shape, 2);
    feed(whole, 0, samples);
    const auto& expected = whole.finish();
    for (edmd::Summing summing : {edmd::Summing::now, edmd::Summing::background, edmd::Summing::deferred}) {
        SCOPED_TRACE(static_cast<int>(summing));
        edmd::CorrelatorShape this_shape = shape;
        this_shape.summing = summing;
        edmd::Correlator first(particles, this_shape, 2);
        feed(first, 0, stop);
        edmd::StateWriter out;
        first.save(out);
        edmd::Correlator resumed(particles, this_shape, 2);
        edmd::StateReader in(out.bytes());
        resumed.restore(in);
        EXPECT_TRUE(in.done());
        feed(resumed, stop, samples);
        const auto& got = resumed.finish();
        EXPECT_EQ(expected.vacf, got.vacf);
        EXPECT_EQ(expected.msd, got.msd);
        EXPECT_EQ(expected.origins, got.origins);
        edmd::CorrelatorShape other = this_shape;
        other.levels = 8;
        edmd::Correlator wrong(particles, other, 2);
        edmd::StateReader again(out.bytes());
        EXPECT_THROW(wrong.restore(again), edmd::CheckpointError);
        other = this_shape;
        other.summing = summing == edmd::Summing::now ? edmd::Summing::background : edmd::Summing::now;
        edmd::Correlator other_summing(particles, other, 2);
        edmd::StateReader once_more(out.bytes());
        EXPECT_THROW(other_summing.restore(once_more), edmd::CheckpointError);
    }
}

// The kernels compiled for each instruction set (AVX-512, AVX2 with FMA, portable) do the same
// operations in the same order with exactly rounded fma: on random columns, every version this
// processor runs gives the same bits, for both sums, several lag groups and a tile's sub-range.
TEST(CorrelatorKernels, EveryInstructionSetGivesTheSameBits) {
    namespace k = edmd::kernels;
    const k::Kernels* versions[3];
    const int count = k::runnable_kernels(versions, 3);
    ASSERT_GE(count, 1);
    EXPECT_EQ(std::string(versions[count - 1]->instruction_set), "portable");
    if (count == 1) GTEST_SKIP() << "only the portable kernels run on this processor";
    const std::size_t stride = 3 * k::lanes * 5, samples = 40;  // 5 chunks of columns, 40 samples
    edmd::LargeArray<float> data(samples * 2 * 3 * stride);
    gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 5);
    for (float& x : data) x = static_cast<float>(gsl_ran_gaussian(rng, 1.0));
    gsl_rng_free(rng);
    std::vector<const float*> now, terms;
    for (std::size_t t = 0; t < samples; ++t) {
        now.push_back(&data[(2 * t) * 3 * stride]);
        now.push_back(&data[(2 * t + 1) * 3 * stride]);
    }
    for (std::size_t t = 0; t + 3 < samples; ++t)
        for (std::size_t point = 0; point < 4; ++point) terms.push_back(now[2 * (t + point) + 1]);
    std::vector<k::LagRun> runs;
    for (std::size_t lag = 0; lag < 16; ++lag) runs.push_back({20, 12, lag});
    const std::size_t begin = k::lanes, end = 4 * k::lanes;  // a sub-range, as a tile is
    std::vector<double> first(12 * runs.size()), other(12 * runs.size());
    for (int kind = 0; kind < 2; ++kind) {
        auto sum = [&](const k::Kernels& v, std::vector<double>& out) {
            std::fill(out.begin(), out.end(), 0.25);  // the kernels add to what is there
            if (kind == 0)
                v.sampled(now.data(), runs.data(), runs.size(), stride, begin, end, out.data());
            else
                v.windowed(terms.data(), runs.data(), runs.size(), stride, begin, end, out.data());
        };
        sum(*versions[0], first);
        for (int v = 1; v < count; ++v) {
            sum(*versions[v], other);
            for (std::size_t c = 0; c < first.size(); ++c)
                ASSERT_EQ(std::bit_cast<std::uint64_t>(first[c]), std::bit_cast<std::uint64_t>(other[c]))
                    << (kind == 0 ? "sampled" : "windowed") << " sum " << c << ": " << versions[0]->instruction_set
                    << " against " << versions[v]->instruction_set;
        }
        EXPECT_NE(first[12], 0.25);
    }
}
