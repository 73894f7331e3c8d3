// Where the method can fail: deep overlaps in dense runs, and inelastic collapse (with and without
// the TC model of Luding & McNamara, Granular Matter 1, 113 (1998)).
#include <gtest/gtest.h>

#include "helpers.hpp"

using edmd::SimulationError;

namespace {

// Three spheres in a row along x; the first moves onto the other two at unit speed.
edmd::Simulation trio(double restitution, double tc_time) {
    edmd::Dynamics d;
    d.box_length = 10.0;
    d.restitution = restitution;
    d.tc_time = tc_time;
    return edmd::Simulation(d, {{2, 5, 5}, {3.5, 5, 5}, {5, 5, 5}}, {{1, 0, 0}, {0, 0, 0}, {0, 0, 0}});
}

void run_trio_until(edmd::Simulation& sim, double t) {
    for (int event = 0; event < 100000 && sim.time() < t; ++event) sim.step();
}

}  // namespace

class DenseRun : public ::testing::TestWithParam<std::pair<double, double>> {};

TEST_P(DenseRun, NoOverlapBeyondRoundOff) {
    const auto [restitution, shear_rate] = GetParam();
    const int n = 500;
    auto sim = test::make_simulation(test::make_config(n, 0.59, restitution, shear_rate, 51));
    sim.run_collisions(20000LL * n);  // 2×10⁴ collisions per particle
    // The engine stops past 1e-9 d on its own; check the record and an independent O(N²) scan.
    EXPECT_LT(sim.counters().max_overlap, 1e-9);
    EXPECT_LT(sim.deepest_overlap_at(sim.time()), 1e-9);
    std::printf("phi 0.59 e %.2f shear %.1f: max overlap %.3g d, overlaps > 1e-12 d: %lld\n", restitution,
                shear_rate, sim.counters().max_overlap, static_cast<long long>(sim.counters().overlaps));
}

INSTANTIATE_TEST_SUITE_P(Phi059, DenseRun, ::testing::Values(std::pair{1.0, 0.0}, std::pair{0.9, 1.0}));

// Long runs reach t ~ 10^4, where the last bit of a time is ~10^-12: computed with absolute times,
// contact distances would carry |v| × 10^-12 errors (overlaps of ~10^-11 d, millions of them in the
// paper's runs). The engine's clocks count from a moving origin, so the overlaps stay at the
// round-off of O(1) numbers. Dilute and elastic (long free flights, t ≈ 8000 at the end; 6000 sheared), and
// sheared (the Lees–Edwards epoch clock shifts too).
TEST(LongRun, OverlapsStayAtRoundOffOfUnitNumbersLateInTheRun) {
    for (const double shear_rate : {0.0, 1.0}) {
        const int n = 108;
        auto sim = test::make_simulation(test::make_config(n, 0.2, shear_rate > 0 ? 0.9 : 1.0, shear_rate, 77));
        sim.run_collisions(20000LL * n);
        EXPECT_GT(sim.time(), 4000.0) << "the run must reach times whose last bit matters";
        EXPECT_LT(sim.counters().max_overlap, 1e-13) << "shear " << shear_rate;
        EXPECT_EQ(sim.counters().overlaps, 0) << "overlaps beyond 1e-12 d, shear " << shear_rate;
        std::printf("N 108 phi 0.2 shear %.0f: t = %.0f, max overlap %.3g d\n", shear_rate, sim.time(),
                    sim.counters().max_overlap);
    }
}

TEST(Collapse, ThreeSpheresBelowTheCriticalRestitutionCollapse) {
    // McNamara & Young (1994): three spheres in a row collapse for e < 7 − 4√3 ≈ 0.0718.
    for (const double e : {0.05, 0.07}) {
        auto sim = trio(e, 0.0);
        EXPECT_THROW(run_trio_until(sim, 50.0), SimulationError) << "e = " << e;
        EXPECT_LT(sim.counters().collisions, 100) << "the detector must stop the run at once";
        try {
            auto again = trio(e, 0.0);
            run_trio_until(again, 50.0);
        } catch (const SimulationError& error) {
            EXPECT_NE(std::string(error.what()).find("inelastic collapse"), std::string::npos) << error.what();
        }
    }
}

TEST(Collapse, ThreeSpheresAboveTheCriticalRestitutionSeparate) {
    for (const double e : {0.075, 0.2}) {
        auto sim = trio(e, 0.0);
        EXPECT_NO_THROW(run_trio_until(sim, 50.0)) << "e = " << e;
        EXPECT_GE(sim.time(), 50.0);
        EXPECT_LT(sim.counters().collisions, 50);
        // Momentum is shared, never lost: the three end up moving apart at total momentum 1.
        EXPECT_NEAR(sim.momentum().x, 1.0, 1e-12);
    }
}

TEST(Collapse, TcModelLetsTheCollapsingTrioRunOn) {
    auto sim = trio(0.05, 1e-3);
    EXPECT_NO_THROW(run_trio_until(sim, 50.0));
    EXPECT_GE(sim.time(), 50.0);
}

TEST(Collapse, DenseShearedSystemCollapsesWithoutTcAndCompletesWithIt) {
    // e = 0.5 at φ = 0.59 under shear: found by a scan (e ∈ {0.3, 0.5}, φ ∈ {0.5, 0.59}); this case
    // collapses after ~5×10³ collisions without the TC model.
    auto config = test::make_config(500, 0.59, 0.5, 1.0, 5);
    auto without = test::make_simulation(config);
    EXPECT_THROW(without.run_collisions(500 * 500), SimulationError);
    config.tc_time = 1e-4;
    auto with = test::make_simulation(config);
    EXPECT_NO_THROW(with.run_collisions(500 * 500));
    EXPECT_LT(with.counters().max_overlap, 1e-9);
}
