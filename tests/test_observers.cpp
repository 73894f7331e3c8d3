// Observers on real runs: multiple-tau against exact, the affine-free MSD, Green–Kubo consistency,
// and the guarantee that observing does not change the dynamics.
#include <gtest/gtest.h>

#include "helpers.hpp"
#include <cstring>

#include "run.hpp"

using edmd::Vec3;

namespace {

// Feeds both correlators from one run, sampling every `interval` by extrapolation.
void sample_run(edmd::Simulation& sim, double interval, int samples, edmd::Correlator& exact,
                edmd::Correlator& multitau) {
    const int n = sim.size();
    std::vector<Vec3> u(n), d(n);
    const double t0 = sim.time();
    for (int k = 0; k < samples; ++k) {
        const double t = t0 + k * interval;
        while (sim.next_event_time() < t) sim.step();
        for (int id = 0; id < n; ++id) {
            u[id] = sim.fluctuating_velocity_at(id, t);
            d[id] = sim.affine_free_position_at(id, t);
        }
        exact.add(u, d, 0);
        multitau.add(u, d, 0);
    }
}

double psi(const edmd::CorrelationSums& s, std::size_t lag) {
    const double* c = &s.vacf[9 * lag];
    const double* c0 = &s.vacf[0];
    return (c[0] + c[4] + c[8]) / static_cast<double>(s.origins[lag]) /
           ((c0[0] + c0[4] + c0[8]) / static_cast<double>(s.origins[0]));
}

}  // namespace

TEST(Observers, MultipleTauAgreesWithExactWithinOnePercentOfPsiZero) {
    auto sim = test::make_simulation(test::make_config(108, 0.4, 1.0, 0.0, 61));
    sim.run_collisions(108 * 200);
    // Mean free time at φ = 0.4 is ~0.05: sample at a quarter of it.
    const double interval = 0.0125;
    edmd::Correlator exact(108, edmd::Correlator::exact_shape(600, interval), 1);
    edmd::Correlator multitau(108, {8, 16, 2, 16, interval}, 1);
    sample_run(sim, interval, 20000, exact, multitau);
    const auto& e = exact.finish();
    const auto& m = multitau.finish();
    int compared = 0;
    for (std::size_t k = 0; k < m.lags(); ++k) {
        const auto lag = m.lag_steps[k];
        if (lag >= static_cast<std::int64_t>(e.lags())) break;
        EXPECT_NEAR(psi(m, k), psi(e, static_cast<std::size_t>(lag)), 0.01) << "lag " << lag << " samples";
        ++compared;
    }
    EXPECT_GT(compared, 50);  // levels 0 to 5, lags up to 480 samples (6 τ)
}

// The MSD of one trajectory by both modes: the multiple-tau pairs decimated positions, so its
// local slope d ln MSD / d ln t follows the exact correlator's (every origin) at every lag they
// share. Its origins are a subset (every 2^l-th), so the two differ by sampling alone: within a
// level both lags of a slope share their origins and the difference cancels to ~0.001; at a level's
// first lag the two lags use different subsets and it is largest (0.005 here, seed 65). Under shear
// at φ = 0.45 (e = 0.9), N = 500, 12000 samples at 0.01 τ, lags 0.15 τ ... 4.8 τ.
TEST(Observers, MultipleTauMsdHasTheExactCorrelatorsLocalSlopeAtEveryLag) {
    auto sim = test::make_simulation(test::make_config(500, 0.45, 0.9, 1.0, 65));
    sim.run_collisions(500 * 100);
    const double interval = 0.01;
    edmd::Correlator exact(500, edmd::Correlator::exact_shape(500, interval), 1);
    edmd::Correlator multitau(500, {6, 16, 2, 16, interval}, 1);
    sample_run(sim, interval, 12000, exact, multitau);
    const auto& e = exact.finish();
    const auto& m = multitau.finish();
    auto msd = [](const edmd::CorrelationSums& s, std::size_t k) {
        return (s.msd[3 * k] + s.msd[3 * k + 1] + s.msd[3 * k + 2]) / static_cast<double>(s.origins[k]);
    };
    int compared = 0;
    double worst = 0.0;
    for (std::size_t k = 2; k < m.lags(); ++k) {
        const auto lag = m.lag_steps[k], previous = m.lag_steps[k - 1];
        if (lag >= static_cast<std::int64_t>(e.lags())) break;
        const double ratio = std::log(static_cast<double>(lag) / static_cast<double>(previous));
        const double slope_m = std::log(msd(m, k) / msd(m, k - 1)) / ratio;
        const double slope_e = std::log(msd(e, static_cast<std::size_t>(lag)) / msd(e, static_cast<std::size_t>(previous))) / ratio;
        EXPECT_NEAR(slope_m, slope_e, 0.01) << "lag " << lag << " samples";
        worst = std::max(worst, std::fabs(slope_m - slope_e));
        ++compared;
    }
    EXPECT_GT(compared, 40);  // levels 0 to 5, lags to 480 samples
    std::printf("MSD local slopes, multiple-tau against exact: worst difference %.4f over %d lags\n", worst, compared);
}

// The affine-free displacement in x is ∫Δu_x dt = ∫(V_x − γ̇(Y − L/2)) dt, with V_x and Y the
// velocity and position of the continuous (unwrapped) trajectory: the unwrapped displacement in x
// less γ̇ ∫(Y − L/2) dt. Here the unwrapped x is position + image · box edges (edges row (γ̇Lt, L, 0))
// and the integral of Y is summed by the test itself over every event: between two events every
// sphere flies freely, so Y is linear and the trapezoid is exact. At rest the correction vanishes
// and the affine-free displacement is the plain unwrapped one; under shear (N = 108, 300
// collisions per sphere, about 60 strain units) it is what the mean flow does not carry. An
// affine-free x integrated from the lab-frame v_x would miss by γ̇ ∫(y − L/2) dt, of order L per
// unit strain.
class AffineFree : public ::testing::TestWithParam<double> {};

TEST_P(AffineFree, DisplacementIsTheUnwrappedOneLessTheMeanFlowsShare) {
    const double shear_rate = GetParam();
    const int n = 108;
    auto sim = test::make_simulation(test::make_config(n, 0.3, shear_rate > 0 ? 0.9 : 1.0, shear_rate, 62));
    sim.run_collisions(n * 20);
    const double L = sim.dynamics().box_length;
    auto unwrapped = [&](int id, double t) {
        Vec3 r = sim.position_at(id, t);
        r.x += sim.image(id)[0] * L + sim.image(id)[1] * sim.unwrapped_offset(t);
        r.y += sim.image(id)[1] * L;
        r.z += sim.image(id)[2] * L;
        return r;
    };
    const double t0 = sim.time();
    std::vector<Vec3> start(n), affine_start(n);
    std::vector<double> y_integral(n, 0.0), y_last(n);
    for (int id = 0; id < n; ++id) {
        start[id] = unwrapped(id, t0);
        affine_start[id] = sim.affine_free_position_at(id, t0);
        y_last[id] = start[id].y;
    }
    double t_last = t0;
    const std::int64_t target = sim.counters().collisions + 300LL * n;
    while (sim.counters().collisions < target) {
        const double t = sim.step().time;
        if (t == t_last) continue;
        for (int id = 0; id < n; ++id) {
            const double y = unwrapped(id, t).y;  // continuous in time: the same just before the event
            y_integral[id] += 0.5 * (y + y_last[id] - L) * (t - t_last);
            y_last[id] = y;
        }
        t_last = t;
    }
    const double t = sim.time();
    double largest = 0.0, typical = 0.0, mean_flow = 0.0;
    for (int id = 0; id < n; ++id) {
        Vec3 expected = unwrapped(id, t) - start[id];
        expected.x -= shear_rate * y_integral[id];
        const Vec3 affine_free = sim.affine_free_position_at(id, t) - affine_start[id];
        largest = std::max(largest, edmd::norm(affine_free - expected));
        typical += edmd::norm(expected) / n;
        mean_flow += std::fabs(shear_rate * y_integral[id]) / n;
    }
    // Both sides add ~10^5 flights of O(1) numbers, each with round-off ~1e-16 of the box-sized
    // coordinates (L ≈ 7): ~1e-11 d when they random-walk; 1e-9 d is the bound. The bug the test
    // is after misses by the mean flow's share, ~10 d here.
    EXPECT_LT(largest, 1e-9) << "typical displacement " << typical << ", mean flow's share " << mean_flow;
    EXPECT_GT(typical, 1.0);
    if (shear_rate > 0) {
        EXPECT_GT(mean_flow, 10.0 * typical) << "the test must see a mean-flow share far above the displacement";
    }
    std::printf("shear %.1f: worst %.3g d, typical displacement %.3g d, mean flow's share %.3g d\n", shear_rate, largest,
                typical, mean_flow);
}

INSTANTIATE_TEST_SUITE_P(RestAndShear, AffineFree, ::testing::Values(0.0, 1.0));

TEST(Observers, AffineFreeDisplacementIsContinuousAcrossTheShearedBoundary) {
    edmd::Dynamics d;
    d.box_length = 5.0;
    d.shear_rate = 1.3;
    edmd::Simulation sim(d, {{1.0, 4.8, 1.0}, {3.0, 2.5, 3.5}}, {{0.3, 1.0, 0.1}, {0, 0, 0}});
    // Sphere 0 crosses y = L at t = 0.2. Before, Δu_x = 0.3 − 1.3 (y − 2.5) with y = 4.8 + t.
    auto exact_dx = [](double t) { return 0.3 * t - 1.3 * (2.3 * t + 0.5 * t * t); };
    const Vec3 start = sim.affine_free_position_at(0, 0.0);
    const Vec3 before = sim.affine_free_position_at(0, 0.15) - start;
    EXPECT_NEAR(before.x, exact_dx(0.15), 1e-14);
    while (sim.image(0)[1] == 0) sim.step();
    const Vec3 after = sim.affine_free_position_at(0, 0.25) - start;
    EXPECT_NEAR(after.x, exact_dx(0.25), 1e-13);
    EXPECT_NEAR(after.y, 0.25, 1e-13);  // unwrapped y keeps growing through the boundary
    EXPECT_NEAR(after.z, 0.025, 1e-14);
}

TEST(Observers, GreenKuboDiffusionMatchesTheMeanSquaredDisplacement) {
    // Elastic N = 500 at φ = 0.3. D from the slope of the MSD over t in [2, 6] against the running
    // integral of the VACF over the same window (they are the same quantity for a stationary process:
    // d⟨Δr²⟩/dt = 2 ∫₀ᵗ ⟨v(0)·v(s)⟩ ds), each with its error from 10 blocks.
    auto config = test::make_config(500, 0.3, 1.0, 0.0, 63);
    config.equilibration = 200;
    config.production = 4000;
    config.blocks = 10;
    config.interval = 0.025;
    const edmd::RunResult run = edmd::execute_run(config);
    const auto& s = run.correlations;
    const std::size_t lags = s.lags();
    std::vector<double> d_msd, d_gk;
    for (int b = 0; b < s.blocks; ++b) {
        std::vector<double> time, vacf, msd;
        for (std::size_t k = 0; k < lags; ++k) {
            const std::size_t at = static_cast<std::size_t>(b) * lags + k;
            if (s.origins[at] == 0) break;
            const double norm = 500.0 * static_cast<double>(s.origins[at]);
            time.push_back(static_cast<double>(s.lag_steps[k]) * config.interval);
            vacf.push_back((s.vacf[9 * at] + s.vacf[9 * at + 4] + s.vacf[9 * at + 8]) / norm);
            msd.push_back((s.msd[3 * at] + s.msd[3 * at + 1] + s.msd[3 * at + 2]) / norm);
        }
        // Least-squares slope of the MSD over the window; running integral (trapezoid) of the VACF.
        double sx = 0, sy = 0, sxx = 0, sxy = 0, integral = 0, mean_integral = 0;
        int points = 0;
        for (std::size_t k = 1; k < time.size(); ++k) {
            integral += 0.5 * (vacf[k] + vacf[k - 1]) * (time[k] - time[k - 1]);
            if (time[k] < 2.0 || time[k] > 6.0) continue;
            sx += time[k]; sy += msd[k]; sxx += time[k] * time[k]; sxy += time[k] * msd[k];
            mean_integral += integral;
            ++points;
        }
        ASSERT_GT(points, 3);
        d_msd.push_back((points * sxy - sx * sy) / (points * sxx - sx * sx) / 6.0);
        d_gk.push_back(mean_integral / points / 3.0);
    }
    const test::Estimate a = test::block_estimate(d_msd), g = test::block_estimate(d_gk);
    // Errors from 10 blocks: the difference over its error follows Student's t with 9 degrees of
    // freedom, so 3.25 errors is a two-sided 1 % test. (The multiple-tau levels correlate block
    // means, which smooths the VACF slightly: D from it has come out ~1 % high in every trajectory
    // tried, within this bound.)
    EXPECT_LT(std::fabs(a.mean - g.mean), 3.25 * std::hypot(a.error, g.error))
        << "D from MSD " << a.mean << " ± " << a.error << ", from the VACF " << g.mean << " ± " << g.error;
    std::printf("phi 0.3: D(MSD) = %.5f +- %.5f, D(Green-Kubo) = %.5f +- %.5f\n", a.mean, a.error, g.mean, g.error);
}

TEST(Observers, ObservingDoesNotChangeTheDynamics) {
    auto config = test::make_config(256, 0.45, 0.9, 1.0, 64);
    config.equilibration = 50;
    config.production = 300;
    config.correlator = "off";
    const edmd::RunResult quiet = edmd::execute_run(config);
    config.correlator = "multitau";
    config.interval = 0.003;
    const edmd::RunResult observed = edmd::execute_run(config);
    EXPECT_GT(observed.samples, 1000);
    ASSERT_EQ(quiet.final.positions.size(), observed.final.positions.size());
    for (std::size_t i = 0; i < quiet.final.positions.size(); ++i) {
        // Bit for bit: the same collisions in the same order.
        ASSERT_EQ(std::memcmp(&quiet.final.positions[i], &observed.final.positions[i], sizeof(Vec3)), 0) << i;
        ASSERT_EQ(std::memcmp(&quiet.final.velocities[i], &observed.final.velocities[i], sizeof(Vec3)), 0) << i;
    }
    EXPECT_EQ(quiet.counters.collisions, observed.counters.collisions);
    EXPECT_EQ(quiet.final.time, observed.final.time);
}

TEST(Observers, ThermoRecordsAddUpToTheProductionAveragesAndSnapshotsComeOnTime) {
    auto config = test::make_config(256, 0.45, 0.9, 1.0, 65);
    config.equilibration = 50;
    config.production = 400;
    config.thermo_interval = 0.25;
    config.snapshot_interval = 1.0;
    config.correlator = "off";
    const edmd::RunResult run = edmd::execute_run(config);
    const double t0 = run.production.start_time, duration = run.final.time - t0;
    ASSERT_GT(duration, 3.0);
    EXPECT_EQ(run.thermo.size(), static_cast<std::size_t>(std::floor(duration / 0.25)) + 1);
    // Snapshots at t0, t0 + 1, ... (the run file adds the final state).
    EXPECT_EQ(run.frames.size(), static_cast<std::size_t>(std::floor(duration / 1.0)) + 1);
    for (std::size_t k = 0; k < run.frames.size(); ++k) EXPECT_DOUBLE_EQ(run.frames[k].time, t0 + k * 1.0);
    EXPECT_LT(run.frames.back().time, run.final.time);
    // Every record holds the production sums up to its time: the last one plus the rest of the
    // flights equals the final sums, and its energy balance E(t) − E(t0) = W − D holds to round-off.
    const edmd::ThermoRecord& last = run.thermo.back();
    EXPECT_LE(last.sums.dissipated, run.production.dissipated);
    const double work = edmd::shear_work(last.sums, 1.0);
    const double balance = last.kinetic_energy - run.production_start.kinetic_energy - (work - last.sums.dissipated);
    EXPECT_LT(std::fabs(balance), 1e-9 * (std::fabs(work) + last.sums.dissipated));
    EXPECT_EQ(run.thermo.front().time, t0);
    EXPECT_EQ(run.thermo.front().sums.dissipated, 0.0);
}
