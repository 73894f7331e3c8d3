// The analysis: jackknife errors on synthetic blocks with known variance, pooling of seeds, and
// the vacf table of a real run (ψ(0) = 1, isotropy at rest).
#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <cmath>
#include <cstdint>
#include <numbers>

#include "blocks.hpp"
#include "crystallisation.hpp"
#include "delaunay.hpp"
#include "fit.hpp"
#include "hard_spheres.hpp"
#include "order.hpp"
#include "summary_table.hpp"

using analysis::PooledBlocks;

namespace {

// One lag, one component; block b holds weights[b] origins, each an independent value of
// variance sigma0², so that its mean is N(mu, sigma0² / weights[b]).
analysis::RunData synthetic_run(gsl_rng* rng, const std::vector<std::int64_t>& weights, double mu, double sigma0) {
    analysis::RunData run;
    run.path = "synthetic.h5";
    run.state.particles = 1;
    run.msd.components = 3;
    run.msd.lag = {1.0};
    run.msd.lag_steps = {1};
    run.msd.blocks = static_cast<int>(weights.size());
    for (const std::int64_t weight : weights) {
        const double w = static_cast<double>(weight);
        const double mean = mu + gsl_ran_gaussian(rng, sigma0 / std::sqrt(w));
        run.msd.sum.insert(run.msd.sum.end(), {w * mean, w * mean, w * mean});
        run.msd.origins.push_back(weight);
    }
    return run;
}

// `blocks` blocks of 100 origins each, whose means are N(mu, sigma²).
analysis::RunData synthetic_run(gsl_rng* rng, int blocks, double mu, double sigma) {
    return synthetic_run(rng, std::vector<std::int64_t>(static_cast<std::size_t>(blocks), 100), mu, 10.0 * sigma);
}

double mean_squared_error_bar(int seeds, int trials) {
    gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 17);
    double sum = 0.0;
    for (int t = 0; t < trials; ++t) {
        std::vector<analysis::RunData> runs;
        for (int s = 0; s < seeds; ++s) runs.push_back(synthetic_run(rng, 10, 2.0, 0.3));
        const PooledBlocks pooled = analysis::pool(runs, false);
        const analysis::Estimate e =
            analysis::Jackknife(pooled).estimate([](const std::vector<double>& m) { return m[0]; });
        sum += e.error * e.error;
    }
    gsl_rng_free(rng);
    return sum / trials;
}

}  // namespace

namespace {

// `blocks` blocks of unequal size, as the multiple-tau correlator gives at long lags: block b
// holds w_b = round(100 (1 + b / (blocks - 1))) origins (100 to 200), each origin an independent
// value of variance sigma0², so the block mean is N(mu, sigma0² / w_b) and the pooled mean
// Σ sum / Σ w has the variance sigma0² / Σ w exactly. Returns the mean over `trials` of the
// squared jackknife error, divided by that known variance.
double jackknife_variance_ratio(int blocks, int trials, unsigned long seed) {
    gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, seed);
    const double mu = 2.0, sigma0 = 3.0;
    std::vector<std::int64_t> weights;
    double total = 0.0;
    for (int b = 0; b < blocks; ++b) {
        weights.push_back(std::llround(100.0 * (1.0 + static_cast<double>(b) / (blocks - 1))));
        total += static_cast<double>(weights.back());
    }
    double sum = 0.0;
    for (int t = 0; t < trials; ++t) {
        const analysis::RunData run = synthetic_run(rng, weights, mu, sigma0);
        const analysis::Estimate e = analysis::Jackknife(analysis::pool({run}, false))
                                         .estimate([](const std::vector<double>& m) { return m[0]; });
        sum += e.error * e.error;
    }
    gsl_rng_free(rng);
    return sum / trials / (sigma0 * sigma0 / total);
}

}  // namespace

// The jackknife variance of the pooled mean against the known variance, with unequal blocks.
// Where the 2 % comes from: (1) the delete-one jackknife of a weighted mean is not exactly
// unbiased when the weights differ; for these weights its expectation is, computed exactly as the
// quadratic form it is in the block means, 1.0055 (n = 10) and 1.0010 (n = 40) times the true
// variance. (2) 20000 trials: the mean of the squared error bars scatters by √(2/(n−1)/20000),
// 0.33 % at n = 10 and 0.16 % at n = 40. So 2 % allows (2 − 0.55)/0.33 = 4.4 standard errors at
// n = 10 and 12 at n = 40 (a false alarm below 1e-5). A variance scaled by n/(n−1) instead of
// (n−1)/n is (n/(n−1))² too large: +23 % at n = 10, +5.2 % at n = 40 (20 standard errors past the
// limit), so either block count catches it.
TEST(Analysis, JackknifeVarianceOfUnequalBlocksMatchesTheKnownVarianceWithinTwoPercent) {
    EXPECT_NEAR(jackknife_variance_ratio(10, 20000, 17), 1.0, 0.02) << "n = 10 blocks";
    EXPECT_NEAR(jackknife_variance_ratio(40, 20000, 18), 1.0, 0.02) << "n = 40 blocks";
}

TEST(Analysis, PoolingTwoSeedsHalvesTheVariance) {
    const double one = mean_squared_error_bar(1, 4000), two = mean_squared_error_bar(2, 4000);
    EXPECT_NEAR(two / one, 0.5, 0.05);
}

TEST(Analysis, PoolingRefusesAnotherStatePoint) {
    gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
    auto a = synthetic_run(rng, 4, 1.0, 0.1), b = synthetic_run(rng, 4, 1.0, 0.1);
    b.state.packing_fraction = 0.3;
    b.path = "other.h5";
    gsl_rng_free(rng);
    try {
        analysis::pool({a, b}, false);
        FAIL() << "two state points must not be pooled";
    } catch (const analysis::InputError& e) {
        EXPECT_NE(std::string(e.what()).find("other.h5"), std::string::npos);
    }
}

namespace {

// A run of `blocks` blocks, one lag: block b has mean `values[b]` over 100 origins and ends at
// time b + 1; the crystallisation watch reads 0 until `crystal_from`, then 0.5.
analysis::RunData watched_run(const std::vector<double>& values, double crystal_from, const std::string& path) {
    analysis::RunData run;
    run.path = path;
    run.state.particles = 1;
    run.msd.components = 3;
    run.msd.lag = {1.0};
    run.msd.lag_steps = {1};
    run.msd.blocks = static_cast<int>(values.size());
    auto& series = run.totals.solid_fraction;
    series.present = true;
    for (std::size_t b = 0; b < values.size(); ++b) {
        run.msd.sum.insert(run.msd.sum.end(), {100 * values[b], 100 * values[b], 100 * values[b]});
        run.msd.origins.push_back(100);
        const double end = static_cast<double>(b + 1);
        run.totals.block_end_time.push_back(end);
        series.step.push_back(static_cast<std::int64_t>(b + 1));
        series.time.push_back(end);
        series.value.push_back(end >= crystal_from ? 0.5 : 0.0);
    }
    return run;
}

double pooled_mean(const PooledBlocks& pooled) { return analysis::block_means(pooled, -1)[0]; }

}  // namespace

// Fluid-only pooling keeps exactly the blocks that end before the first record above the
// threshold: here blocks ending at 1, 2, 3 of a run that crystallised at 4 (values 1, 2, 3 kept;
// the crystal's 10s dropped), and every block of a run that never did.
TEST(Analysis, FluidOnlyPoolingDropsTheBlocksAfterCrystallisation) {
    const auto a = watched_run({1, 2, 3, 10, 10}, 4.0, "a.h5");
    const auto b = watched_run({4, 5}, INFINITY, "b.h5");
    const PooledBlocks all = analysis::pool({a, b}, false);
    EXPECT_EQ(all.blocks, 7);
    const PooledBlocks fluid = analysis::pool({a, b}, false, {.fluid_only = true});
    ASSERT_EQ(fluid.blocks, 5);
    EXPECT_DOUBLE_EQ(pooled_mean(fluid), (1 + 2 + 3 + 4 + 5) / 5.0);
    ASSERT_EQ(fluid.kept.size(), 2u);
    EXPECT_EQ(fluid.kept[0].kept, 3);
    EXPECT_EQ(fluid.kept[0].blocks, 5);
    EXPECT_EQ(fluid.kept[1].kept, 2);
    // A record above the threshold inside block 2 (at 1.5) drops block 2 and all after it.
    auto mid = watched_run({1, 2, 3}, INFINITY, "mid.h5");
    mid.totals.solid_fraction.time.insert(mid.totals.solid_fraction.time.begin() + 1, 1.5);
    mid.totals.solid_fraction.step.insert(mid.totals.solid_fraction.step.begin() + 1, 1);
    mid.totals.solid_fraction.value.insert(mid.totals.solid_fraction.value.begin() + 1, 0.3);
    EXPECT_EQ(analysis::pool({mid}, false, {.fluid_only = true}).blocks, 1);
    EXPECT_EQ(analysis::fluid_blocks(mid, 3, analysis::crystallisation(analysis::solid_fraction_series(mid)).crystallised_at),
              (std::vector<bool>{true, false, false}));
}

TEST(Analysis, FluidOnlyPoolingRefusesARunWithoutFluidBlocksOrBlockRecords) {
    const auto crystal = watched_run({1, 2}, 0.0, "crystal.h5");
    EXPECT_THROW(analysis::pool({crystal}, false, {.fluid_only = true}), analysis::InputError);
    auto old = watched_run({1, 2}, INFINITY, "old.h5");
    old.totals.block_end_time.clear();
    try {
        analysis::pool({old}, false, {.fluid_only = true});
        FAIL() << "a run without block records cannot be pooled fluid-only";
    } catch (const analysis::InputError& e) {
        EXPECT_NE(std::string(e.what()).find("old.h5"), std::string::npos) << e.what();
    }
}

// Delete-one-run errors: for runs of equal weight the jackknife of the pooled mean is the standard
// error of the run means, sqrt(sum (m_r - m)^2 / (R (R - 1))). The blocks inside each run agree
// here (1, 1 / 3, 3 / 8, 8: perfectly correlated within a run), so the delete-one-block error,
// which counts six independent blocks, is smaller: sqrt(52 / 30) against sqrt(26 / 6).
TEST(Analysis, DeleteOneRunJackknifeGivesTheErrorAcrossRuns) {
    const std::vector<analysis::RunData> runs = {watched_run({1, 1}, INFINITY, "r1.h5"),
                                                 watched_run({3, 3}, INFINITY, "r2.h5"),
                                                 watched_run({8, 8}, INFINITY, "r3.h5")};
    auto mean_of = [](const std::vector<double>& m) { return m[0]; };
    const PooledBlocks by_run = analysis::pool(runs, false, {.jackknife_runs = true});
    EXPECT_EQ(by_run.groups, 3);
    const analysis::Estimate e = analysis::Jackknife(by_run).estimate(mean_of);
    EXPECT_DOUBLE_EQ(e.value, 4.0);
    EXPECT_NEAR(e.error, std::sqrt(26.0 / 6.0), 1e-12);
    const PooledBlocks by_block = analysis::pool(runs, false);
    EXPECT_EQ(by_block.groups, 6);
    EXPECT_NEAR(analysis::Jackknife(by_block).estimate(mean_of).error, std::sqrt(52.0 / 30.0), 1e-12);
    // One run with blocks is too few for errors across runs.
    EXPECT_THROW(analysis::pool({runs[0]}, false, {.jackknife_runs = true}), analysis::InputError);
}

namespace {

std::vector<analysis::Point> fcc(int k, double a) {
    std::vector<analysis::Point> out;
    const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
    for (int x = 0; x < k; ++x)
        for (int y = 0; y < k; ++y)
            for (int z = 0; z < k; ++z)
                for (const auto& b : basis) out.push_back({a * (x + b[0]), a * (y + b[1]), a * (z + b[2])});
    return out;
}

std::vector<double> flat(const std::vector<analysis::Point>& points) {
    std::vector<double> out;
    for (const auto& p : points) out.insert(out.end(), {p.x, p.y, p.z});
    return out;
}

}  // namespace

TEST(Order, PerfectFccHasTheSteinhardtValue) {
    // Nearest neighbours at a/√2 = 1.05, next at a = 1.485: the 1.4 cut-off takes the 12 nearest.
    const double a = 1.485;
    EXPECT_NEAR(analysis::steinhardt_q6(fcc(5, a), {5 * a, 0.0}), 0.5745, 0.001);
    // Rigidly sheared by a whole lattice row, the images line up again: still perfect.
    EXPECT_NEAR(analysis::steinhardt_q6(fcc(5, a), {5 * a, a}), 0.5745, 0.001);
    // Every sphere of a perfect crystal is crystal-like.
    EXPECT_EQ(common::solid_fraction(flat(fcc(5, a)), {5 * a, 0.0}), 1.0);
}

TEST(Order, RandomPointsHaveNoOrder) {
    gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 3);
    std::vector<analysis::Point> points(500);
    const double L = 8.06;
    for (auto& p : points) p = {L * gsl_rng_uniform(rng), L * gsl_rng_uniform(rng), L * gsl_rng_uniform(rng)};
    gsl_rng_free(rng);
    // ~5000 bonds: the noise floor is ~ 1/√bonds ≈ 0.014.
    EXPECT_LT(analysis::steinhardt_q6(points, {L, 0.0}), 0.05);
    EXPECT_LT(common::solid_fraction(flat(points), {L, 0.0}), 0.01);
}

namespace {

struct Coverage {
    double covered = 0.0, mean_error = 0.0, scatter = 0.0, chi2_per_dof = 0.0;
};

// Fits `trials` noisy copies of a known curve (relative noise 5 %) and checks the reported
// intervals for parameter `k` against the truth.
Coverage coverage(const std::string& model, const std::vector<double>& truth, int k, int trials) {
    gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 23);
    std::vector<double> t;
    for (int i = 0; i < 30; ++i) t.push_back(0.2 * std::pow(10.0, i / 29.0 * 1.3));  // 0.2 .. 4
    auto curve = [&](double x) {
        if (model == "power") return truth[0] * std::pow(x, -truth[1]);
        if (model == "exp") return truth[0] * std::exp(-x / truth[1]);
        return truth[0] * std::exp(-std::pow(x / truth[1], truth[2]));
    };
    Coverage c;
    std::vector<double> estimates;
    for (int trial = 0; trial < trials; ++trial) {
        std::vector<double> y, sigma;
        for (const double x : t) {
            sigma.push_back(0.05 * curve(x));
            y.push_back(curve(x) + gsl_ran_gaussian(rng, sigma.back()));
        }
        const analysis::FitResult f = analysis::fit_model(model, t, y, sigma, 0.0, 10.0);
        if (std::fabs(f.values[k] - truth[k]) < 2.0 * f.errors[k]) c.covered += 1.0 / trials;
        c.mean_error += f.errors[k] / trials;
        c.chi2_per_dof += f.chi2_per_dof() / trials;
        estimates.push_back(f.values[k]);
    }
    double mean = 0.0;
    for (const double e : estimates) mean += e / trials;
    for (const double e : estimates) c.scatter += (e - mean) * (e - mean) / (trials - 1);
    c.scatter = std::sqrt(c.scatter);
    gsl_rng_free(rng);
    return c;
}

}  // namespace

class FitCoverage : public ::testing::TestWithParam<std::tuple<std::string, std::vector<double>, int>> {};

TEST_P(FitCoverage, TwoSigmaIntervalsCoverTheTruthAndErrorsMatchTheScatter) {
    const auto& [model, truth, k] = GetParam();
    // 200 trials: the coverage of a true 95 % interval is 0.95 ± 0.015 (binomial); 90–98 % allows
    // the nonlinearity of small samples. The scatter of 200 estimates is known to ±5 %: 20 % room.
    const Coverage c = coverage(model, truth, k, 200);
    EXPECT_GE(c.covered, 0.90) << model;
    EXPECT_LE(c.covered, 0.98) << model;
    EXPECT_NEAR(c.mean_error / c.scatter, 1.0, 0.2) << model;
    EXPECT_NEAR(c.chi2_per_dof, 1.0, 0.1) << model;  // weights are right: χ²/dof averages to 1
}

INSTANTIATE_TEST_SUITE_P(Models, FitCoverage,
                         ::testing::Values(std::tuple{std::string("power"), std::vector<double>{1.0, 2.5}, 1},
                                           std::tuple{std::string("exp"), std::vector<double>{1.0, 0.7}, 1},
                                           std::tuple{std::string("stretched"), std::vector<double>{1.0, 0.7, 0.8}, 2}));

// The errors the report quotes, on data like the correlator's: every block's ψ carries noise that
// is strongly correlated from lag to lag (neighbouring multiple-tau lags share their samples; here
// AR(1) with ρ = 0.95 from one lag to the next), ten blocks are pooled, and the fit is weighted by
// the pooled per-lag errors, as edstat vacf and edstat fit do. On 400 such sets with a known
// exponent the jackknife refit's 95 % interval (Student t, 9 degrees of freedom) must cover the
// truth 90–98 % of the time (the binomial error of 400 trials is 1.1 %), while the model's own
// interval, which takes the lags as independent, covers it far less often (below 80 %): the test
// tells the two apart.
TEST(FitCoverage, JackknifeIntervalsCoverTheTruthUnderLagCorrelatedNoise) {
    gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 41);
    const int blocks = 10, trials = 400, lags = 30;
    const double alpha = 1.8, amplitude = 0.01, rho = 0.95, block_noise = 1e-4 * std::sqrt(blocks);
    std::vector<double> t;
    for (int k = 0; k < lags; ++k) t.push_back(0.3 * std::pow(10.0, static_cast<double>(k) / (lags - 1)));
    int covered = 0, model_covered = 0;
    for (int trial = 0; trial < trials; ++trial) {
        std::vector<std::vector<double>> block(blocks, std::vector<double>(lags));
        for (auto& curve : block) {
            double noise = gsl_ran_gaussian(rng, block_noise);
            for (int k = 0; k < lags; ++k) {
                if (k > 0) noise = rho * noise + std::sqrt(1.0 - rho * rho) * gsl_ran_gaussian(rng, block_noise);
                curve[k] = amplitude * std::pow(t[k], -alpha) + noise;
            }
        }
        // The pooled mean, its delete-one replicates and the jackknife error of each lag.
        std::vector<double> mean(lags, 0.0), sigma(lags, 0.0);
        std::vector<std::vector<double>> replicates(blocks, std::vector<double>(lags, 0.0));
        for (int k = 0; k < lags; ++k) {
            for (int b = 0; b < blocks; ++b) mean[k] += block[b][k] / blocks;
            for (int b = 0; b < blocks; ++b) {
                replicates[b][k] = (mean[k] * blocks - block[b][k]) / (blocks - 1);
                sigma[k] += (replicates[b][k] - mean[k]) * (replicates[b][k] - mean[k]);
            }
            sigma[k] = std::sqrt(sigma[k] * (blocks - 1) / blocks);
        }
        const analysis::FitResult fit = analysis::fit_model("power", t, mean, sigma, 0.0, 100.0);
        const analysis::DataErrors errors = analysis::jackknife_errors(fit, t, replicates, sigma);
        ASSERT_EQ(errors.degrees_of_freedom, blocks - 1);
        covered += errors.low[1] <= alpha && alpha <= errors.high[1];
        const double quantile = analysis::student_t_975(errors.degrees_of_freedom);
        model_covered += std::fabs(fit.values[1] - alpha) <= quantile * fit.errors[1];
    }
    gsl_rng_free(rng);
    const double coverage = static_cast<double>(covered) / trials;
    EXPECT_GE(coverage, 0.90);
    EXPECT_LE(coverage, 0.98);
    EXPECT_LT(static_cast<double>(model_covered) / trials, 0.80);
    std::printf("95 %% intervals covering the truth: jackknife %.3f, model %.3f\n", coverage,
                static_cast<double>(model_covered) / trials);
}

// The power-law rule on data like the correlator's (ten blocks, lag-correlated noise as above):
// the local exponent from neighbouring lags, with its jackknife error, is flat for a true power
// law and rises for an exponential. Over 200 sets each, a power law t^-2 on 0.3 .. 30 (40 lags)
// must show a power-law range at least 90 % of the time, and an exponential of the same range of
// values, exp(-t/τ) with τ = 3, at most 10 % of the time (its local exponent t/τ grows tenfold).
TEST(Fit, PowerLawRangeTellsAPowerLawFromAnExponentialUnderNoise) {
    gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 43);
    const int blocks = 10, lags = 40, trials = 200;
    std::vector<double> t;
    for (int k = 0; k < lags; ++k) t.push_back(0.3 * std::pow(100.0, static_cast<double>(k) / (lags - 1)));
    auto found_fraction = [&](const std::function<double(double)>& truth, double relative_noise) {
        int found = 0;
        for (int trial = 0; trial < trials; ++trial) {
            std::vector<std::vector<double>> block(blocks, std::vector<double>(lags));
            for (auto& curve : block) {
                double noise = gsl_ran_gaussian(rng, 1.0);
                for (int k = 0; k < lags; ++k) {
                    if (k > 0) noise = 0.95 * noise + std::sqrt(1.0 - 0.95 * 0.95) * gsl_ran_gaussian(rng, 1.0);
                    curve[k] = truth(t[k]) * (1.0 + relative_noise * std::sqrt(blocks) * noise);
                }
            }
            // Local exponents of the pooled mean and of every delete-one mean, and their jackknife error.
            auto exponent = [&](const std::vector<double>& y, int k) {
                const int a = std::max(k - 1, 0), b = std::min(k + 1, lags - 1);
                return -(std::log(std::fabs(y[b])) - std::log(std::fabs(y[a]))) / (std::log(t[b]) - std::log(t[a]));
            };
            std::vector<double> mean(lags, 0.0);
            for (int k = 0; k < lags; ++k)
                for (int b = 0; b < blocks; ++b) mean[k] += block[b][k] / blocks;
            std::vector<double> value(lags), error(lags, 0.0);
            for (int k = 0; k < lags; ++k) value[k] = exponent(mean, k);
            for (int b = 0; b < blocks; ++b) {
                std::vector<double> left(lags);
                for (int k = 0; k < lags; ++k) left[k] = (mean[k] * blocks - block[b][k]) / (blocks - 1);
                for (int k = 0; k < lags; ++k) error[k] += std::pow(exponent(left, k) - value[k], 2);
            }
            for (double& e : error) e = std::sqrt(e * (blocks - 1) / blocks);
            // The exponent the fit would give: the mean local exponent over the window.
            double alpha = 0.0;
            for (const double v : value) alpha += v / lags;
            found += analysis::flat_range(t, value, error, alpha, blocks - 1, t.front(), t.back()).found;
        }
        return static_cast<double>(found) / trials;
    };
    const double power = found_fraction([](double x) { return std::pow(x, -2.0); }, 0.01);
    const double exponential = found_fraction([](double x) { return std::exp(-x / 3.0); }, 0.01);
    gsl_rng_free(rng);
    EXPECT_GE(power, 0.90);
    EXPECT_LE(exponential, 0.10);
    std::printf("power-law range found: power law %.3f, exponential %.3f\n", power, exponential);
}

// Student's t at 97.5 %: 12.706 on 1 degree of freedom, 2.262 on 9, 1.960 in the limit (tables).
TEST(Fit, StudentQuantiles) {
    EXPECT_NEAR(analysis::student_t_975(1), 12.706, 1e-3);
    EXPECT_NEAR(analysis::student_t_975(9), 2.262, 1e-3);
    EXPECT_NEAR(analysis::student_t_975(100000), 1.960, 1e-3);
}

// The power-law range: a local exponent flat at 2 within its band over a decade is found there;
// one that drifts from 1.5 to 3 (no power law) has no flat half decade; a band wider than ±0.5
// claims nothing, however flat the values.
TEST(Fit, PowerLawRangeNeedsAFlatResolvedExponentOverHalfADecade) {
    std::vector<double> t, flat, drift, err, wide;
    for (int k = 0; k < 40; ++k) {
        t.push_back(0.1 * std::pow(10.0, k / 20.0));  // two decades, 20 lags a decade
        flat.push_back(2.0);
        drift.push_back(1.5 + 1.5 * k / 39.0);
        err.push_back(0.02);
        wide.push_back(0.3);
    }
    const analysis::PowerLawRange found = analysis::flat_range(t, flat, err, 2.0, 9, 0.2, 5.0);
    EXPECT_TRUE(found.found);
    EXPECT_DOUBLE_EQ(found.from, t[7]);  // the first lag at or after 0.2 and the last before 5
    EXPECT_DOUBLE_EQ(found.to, t[33]);
    EXPECT_FALSE(analysis::flat_range(t, drift, err, 2.25, 9, 0.1, 10.0).found);
    EXPECT_FALSE(analysis::flat_range(t, flat, wide, 2.0, 9, 0.1, 10.0).found);
}

namespace {

// The model and its derivatives in the parameters, written out here from the formulas in fit.hpp
// (not taken from fit.cpp), for the checks below.
std::vector<double> model_gradient(const std::string& model, const std::vector<double>& p, double t, double& y) {
    if (model == "power") {
        y = p[0] * std::pow(t, -p[1]);
        return {std::pow(t, -p[1]), -std::log(t) * y};
    }
    if (model == "exp") {
        const double e = std::exp(-t / p[1]);
        y = p[0] * e;
        return {e, y * t / (p[1] * p[1])};
    }
    const double s = std::pow(t / p[1], p[2]), e = std::exp(-s);
    y = p[0] * e;
    return {e, y * p[2] * s / p[1], -y * s * std::log(t / p[1])};
}

double chi_square(const std::string& model, const std::vector<double>& p, const std::vector<double>& t,
                  const std::vector<double>& y, const std::vector<double>& sigma) {
    double sum = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i) {
        double value = 0.0;
        model_gradient(model, p, t[i], value);
        sum += std::pow((y[i] - value) / sigma[i], 2);
    }
    return sum;
}

}  // namespace

// On noisy data, where the starting guess (a straight line in log space) is not the answer, the
// fit must land on the minimum of χ² (no step of a hundredth of a standard error in any
// parameter lowers it by more than round-off) and report the standard errors of the curvature
// there, sqrt(diag((JᵀWJ)⁻¹)) with J from the model's own derivatives, to 1e-4 (the fit stops
// within about 1e-8 of the minimum in each parameter; J at a point that close differs by less).
TEST(Fit, NoisyFitsLandOnTheChiSquareMinimumWithItsCurvatureErrors) {
    gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 31);
    std::vector<double> t;
    for (int i = 0; i < 30; ++i) t.push_back(0.2 * std::pow(10.0, i / 29.0 * 1.3));
    const std::vector<std::pair<std::string, std::vector<double>>> cases = {
        {"power", {1.3, 2.5}}, {"exp", {0.9, 0.7}}, {"stretched", {1.1, 0.8, 0.7}}};
    for (const auto& [model, truth] : cases) {
        std::vector<double> y, sigma;
        for (const double x : t) {
            double value = 0.0;
            model_gradient(model, truth, x, value);
            sigma.push_back(0.05 * value);
            y.push_back(value + gsl_ran_gaussian(rng, sigma.back()));
        }
        const analysis::FitResult fit = analysis::fit_model(model, t, y, sigma, 0, 10);
        const std::size_t k = truth.size();
        ASSERT_EQ(fit.values.size(), k) << model;
        // Curvature: JᵀWJ at the fitted parameters, inverted (Gauss–Jordan, k <= 3).
        std::vector<std::vector<double>> a(k, std::vector<double>(2 * k, 0.0));
        for (std::size_t i = 0; i < t.size(); ++i) {
            double value = 0.0;
            const std::vector<double> g = model_gradient(model, fit.values, t[i], value);
            for (std::size_t r = 0; r < k; ++r)
                for (std::size_t c = 0; c < k; ++c) a[r][c] += g[r] * g[c] / (sigma[i] * sigma[i]);
        }
        for (std::size_t r = 0; r < k; ++r) a[r][k + r] = 1.0;
        for (std::size_t c = 0; c < k; ++c) {
            const double pivot = a[c][c];
            for (double& v : a[c]) v /= pivot;
            for (std::size_t r = 0; r < k; ++r)
                if (r != c) {
                    const double f = a[r][c];
                    for (std::size_t m = 0; m < 2 * k; ++m) a[r][m] -= f * a[c][m];
                }
        }
        const double chi2 = chi_square(model, fit.values, t, y, sigma);
        EXPECT_NEAR(fit.chi2, chi2, 1e-9 * chi2) << model;
        for (std::size_t r = 0; r < k; ++r) {
            const double error = std::sqrt(a[r][k + r]);
            EXPECT_NEAR(fit.errors[r], error, 1e-4 * error) << model << " parameter " << r;
            for (const double step : {-0.01, 0.01}) {
                std::vector<double> moved = fit.values;
                moved[r] += step * error;
                // A step of 0.01 σ from the minimum raises χ² by 1e-4 (quadratically); from a point
                // 0.01 σ off the minimum it could lower it by as much.
                EXPECT_GT(chi_square(model, moved, t, y, sigma), chi2 + 0.5e-4) << model << " parameter " << r;
            }
        }
    }
    gsl_rng_free(rng);
}

TEST(Fit, AWindowWithoutEnoughPointsIsRefused) {
    EXPECT_THROW(analysis::fit_model("power", {1, 2, 3}, {1, 0.5, 0.3}, {0.1, 0.1, 0.1}, 5, 9), analysis::InputError);
}

namespace {

// A triangular lattice filling the periodic plane of edge L: `columns` sites a row, spacing
// a = L/columns, `rows` rows (even) L/rows apart, every other row moved by a/2; rows = 30 for
// columns = 26 makes the triangles equilateral to 7e-4. With `shift` a whole number of spacings
// the lattice also continues across a Lees–Edwards boundary moved by it.
void triangular_plane(int columns, int rows, double L, std::vector<double>& u, std::vector<double>& v) {
    for (int r = 0; r < rows; ++r)
        for (int c = 0; c < columns; ++c) {
            u.push_back((c + 0.5 * (r % 2) + 0.25) * L / columns);
            v.push_back((r + 0.5) * L / rows);
        }
}

}  // namespace

TEST(Order, DelaunayBondsOfATriangularLatticeGiveQ6OfOne) {
    // A periodic triangulation of V points has exactly 3V edges (Euler on the torus), so the bonds
    // count the periodic images right; every bond angle is a multiple of 60° up to the 7e-4 strain,
    // so q6 and the unbiased ψ6² are 1 to about 1e-5. Also across a sheared boundary (x–y plane,
    // offset 5 spacings), and when the plane is taken from spheres in a slab.
    const double L = 26.0 * 1.05;
    std::vector<double> u, v;
    triangular_plane(26, 30, L, u, v);
    for (const double shift : {0.0, 5.0 * L / 26.0, -3.0 * L / 26.0}) {
        const analysis::PlanarOrder o = analysis::plane_order(u, v, L, shift);
        EXPECT_EQ(o.bonds, 3 * static_cast<int>(u.size())) << shift;
        EXPECT_NEAR(o.q6, 1.0, 1e-4) << shift;
        EXPECT_NEAR(o.psi6_squared, 1.0, 2e-4) << shift;
    }
    for (const std::string plane : {"xz", "xy"}) {
        std::vector<analysis::Point> points;
        for (std::size_t k = 0; k < u.size(); ++k)
            points.push_back(plane == "xz" ? analysis::Point{u[k], 10.2, v[k]} : analysis::Point{u[k], v[k], 10.2});
        points.push_back(plane == "xz" ? analysis::Point{3.0, 20.0, 3.0} : analysis::Point{3.0, 3.0, 20.0});  // off the slab
        const analysis::PlanarOrder o = analysis::planar_q6(points, {L, plane == "xy" ? 5.0 * L / 26.0 : 0.0}, plane, 10.0);
        EXPECT_EQ(o.bonds, 3 * static_cast<int>(u.size())) << plane;
        EXPECT_NEAR(o.q6, 1.0, 1e-4) << plane;
    }
}

// The margin of images is a fast path: its bonds must be exactly those of all eight images (the
// brute-force reference), for dense and dilute random slabs (3 and 0.25 points per d^2 in a
// plane of 4 to 16 d, with and without a Lees–Edwards shift) and for a plane so sparse that the
// margin is too narrow and the slab must be redone with every image (0.1 per d^2). Euler's 3V
// edges hold where the eight images contain every empty circle (not for a handful of points, whose
// circles span more than a period: a limit of the images, with or without the margin).
TEST(Order, DelaunayBondsFromTheImageMarginEqualThoseFromAllImages) {
    gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 8);
    int slabs = 0;
    for (const double L : {4.0, 7.5, 16.0})
        for (const double density : {3.0, 0.25, 0.1})
            for (const double shift : {0.0, 0.37 * L})
                for (int trial = 0; trial < 5; ++trial) {
                    const int n = std::max(4, static_cast<int>(density * L * L));
                    std::vector<double> u(n), v(n);
                    for (int k = 0; k < n; ++k) {
                        u[k] = L * gsl_rng_uniform(rng);
                        v[k] = L * gsl_rng_uniform(rng);
                    }
                    const auto fast = analysis::periodic_delaunay(u, v, L, shift);
                    const auto full = analysis::periodic_delaunay(u, v, L, shift, INFINITY);
                    ASSERT_EQ(fast.size(), full.size()) << "L " << L << " density " << density << " shift " << shift;
                    if (n >= 16) {
                        EXPECT_EQ(static_cast<int>(full.size()), 3 * n) << "a periodic triangulation has 3 V edges";
                    }
                    for (std::size_t b = 0; b < full.size(); ++b) {
                        EXPECT_EQ(fast[b].a, full[b].a);
                        EXPECT_EQ(fast[b].b, full[b].b);
                        EXPECT_EQ(fast[b].du, full[b].du);
                        EXPECT_EQ(fast[b].dv, full[b].dv);
                    }
                    ++slabs;
                }
    gsl_rng_free(rng);
    EXPECT_EQ(slabs, 90);
}

TEST(Order, UnbiasedPsi6OfRandomPointsIsConsistentWithZero) {
    // Uniform random points: the angles of Delaunay bonds carry no sixfold order. q6 = |Σ|/B sits
    // near its noise floor ~1/√B, far above 0; ψ6² = (|Σ|² − B)/(B(B − 1)) averages to ~0. Over
    // 200 slabs of 150 points its mean must lie within 4 standard errors of 0, while q6 stays
    // well above 0.02 (about 1/√450).
    gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 5);
    const double L = 12.0;
    std::vector<double> psi6, q6;
    for (int trial = 0; trial < 200; ++trial) {
        std::vector<double> u(150), v(150);
        for (int k = 0; k < 150; ++k) {
            u[k] = L * gsl_rng_uniform(rng);
            v[k] = L * gsl_rng_uniform(rng);
        }
        const analysis::PlanarOrder o = analysis::plane_order(u, v, L, 0.0);
        EXPECT_EQ(o.bonds, 450);
        psi6.push_back(o.psi6_squared);
        q6.push_back(o.q6);
    }
    gsl_rng_free(rng);
    double mean = 0.0, spread = 0.0, q6_mean = 0.0;
    for (std::size_t k = 0; k < psi6.size(); ++k) {
        mean += psi6[k] / psi6.size();
        q6_mean += q6[k] / q6.size();
    }
    for (const double x : psi6) spread += (x - mean) * (x - mean);
    const double error = std::sqrt(spread / (psi6.size() - 1) / psi6.size());
    EXPECT_LT(std::fabs(mean), 4.0 * error) << mean << " +- " << error;
    EXPECT_GT(q6_mean, 0.02);
}

TEST(Order, DensityProfileShowsTheLayersOfALayeredPacking) {
    // Spheres in planes y = 1, 2, ..., 8 of a box of 8 (8 × 8 a plane, 512): in 0.05 d bins all
    // of them fall in 8 of the 160 bins, each at 20 times the mean density; a uniform random
    // arrangement has no such bin.
    const double L = 8.0;
    std::vector<analysis::Point> layered;
    for (int layer = 0; layer < 8; ++layer)
        for (int i = 0; i < 64; ++i) layered.push_back({(i % 8) + 0.5, layer + 0.52, (i / 8) + 0.5});
    const std::vector<double> profile = analysis::density_profile(layered, L, 0.05);
    ASSERT_EQ(profile.size(), 160u);
    const double mean = 512.0 / (L * L * L);
    int peaks = 0;
    for (std::size_t k = 0; k < profile.size(); ++k) {
        if (profile[k] > 0) {
            EXPECT_NEAR(profile[k] / mean, 20.0, 1e-9) << k;
            EXPECT_EQ(k % 20, 10u) << k;  // y = layer + 0.52 lies in bin 20 layer + 10
            ++peaks;
        }
    }
    EXPECT_EQ(peaks, 8);
}

TEST(Summary, DensityContrastSeesBandsAndNotAUniformLayout) {
    // Ten spheres in each of ten slabs: no contrast. All of them in one slab: std/mean = 3.
    std::vector<double> uniform, banded;
    for (int i = 0; i < 100; ++i) {
        uniform.insert(uniform.end(), {0.5, (i % 10 + 0.5) * 1.0, 0.5});
        banded.insert(banded.end(), {0.5, 4.5, 0.5});
    }
    EXPECT_NEAR(analysis::density_contrast(uniform, 10.0), 0.0, 1e-12);
    EXPECT_NEAR(analysis::density_contrast(banded, 10.0), 3.0, 1e-12);
}

TEST(Summary, ProfileDeviationSeesAPlugAndNotTheLinearShearProfile) {
    // 100 spheres at y = 0.5 ... 9.5 in a box of 10 at shear rate 2: on the line v_x = 2 (y - 5) the
    // deviation is 0; a plug (v_x = 0 everywhere) deviates by the rms of 2 (y - 5) over the slabs.
    std::vector<double> positions, linear, plug;
    double expected = 0.0;
    for (int i = 0; i < 100; ++i) {
        const double y = (i % 10 + 0.5) * 1.0;
        positions.insert(positions.end(), {0.5, y, 0.5});
        linear.insert(linear.end(), {2.0 * (y - 5.0), 1.0, -1.0});
        plug.insert(plug.end(), {0.0, 1.0, -1.0});
        if (i < 10) expected += 4.0 * (y - 5.0) * (y - 5.0) / 10.0;
    }
    EXPECT_NEAR(analysis::profile_deviation(positions, linear, 10.0, 2.0), 0.0, 1e-12);
    EXPECT_NEAR(analysis::profile_deviation(positions, plug, 10.0, 2.0), std::sqrt(expected), 1e-12);
}

// The shared hard-sphere formulas (common/hard_spheres.hpp) at their known limits and against
// numerical derivatives of their own definitions.
TEST(HardSpheres, SoundSpeedIsTheDerivativeOfTheCarnahanStarlingPressure) {
    // An ideal gas: c² = (5/3) T.
    EXPECT_NEAR(common::sound_speed_at_unit_temperature(1e-9), std::sqrt(5.0 / 3.0), 1e-8);
    // c² − (2/3) Z² = d(φZ)/dφ, checked by a central difference of φ Z(φ).
    for (const double phi : {0.1, 0.3, 0.5, 0.59}) {
        const double h = 1e-5;
        const double numeric = ((phi + h) * common::carnahan_starling_z(phi + h) - (phi - h) * common::carnahan_starling_z(phi - h)) / (2 * h);
        const double c = common::sound_speed_at_unit_temperature(phi), z = common::carnahan_starling_z(phi);
        EXPECT_NEAR(c * c - 2.0 / 3.0 * z * z, numeric, 1e-7 * numeric) << "phi " << phi;
    }
}

TEST(HardSpheres, EnskogViscosityHasItsDiluteLimitAndItsDenseFactor) {
    const double eta0 = 1.016 * 5.0 / 16.0 / std::sqrt(std::numbers::pi);
    // Dilute: η = ν ρ → η₀ (1/g → 1, the other terms → 0).
    const double phi = 1e-7;
    EXPECT_NEAR(common::enskog_kinematic_viscosity_at_unit_temperature(phi) * common::number_density(phi), eta0, 1e-5 * eta0);
    // φ = 0.5: g(1) = 0.75 / 0.125 = 6, 4φ = 2, so η/η₀ = 1/6 + 1.6 + 0.7614 · 4 · 6.
    EXPECT_NEAR(common::enskog_kinematic_viscosity_at_unit_temperature(0.5) * common::number_density(0.5) / eta0,
                1.0 / 6.0 + 1.6 + 0.7614 * 24.0, 1e-12);
}
