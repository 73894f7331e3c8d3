// Where the method can fail: deep overlaps in dense runs, and inelastic collapse (with and without
// the TC model of Luding & McNamara, Granular Matter 1, 113 (1998)).
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "helpers.hpp"
#include "oracle.hpp"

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
    // The engine itself stops past overlap_tolerance = 1e-9 d, so a bound there could never fail.
    // Round-off: contact is computed from coordinates up to L ≈ 9.6 d, whose last bit is ~2e-15 d,
    // so a correct engine leaves overlaps of a few 1e-15 d (3e-15 seen here over 10^7 collisions).
    // 1e-12 d, the engine's own counting threshold, is several hundred times that, and a predictor
    // that lost precision (e.g. the cancelling root (−b − √(b² − ac))/a) goes beyond it.
    EXPECT_EQ(sim.counters().overlaps, 0) << "collisions found overlapping by more than 1e-12 d";
    EXPECT_LT(sim.counters().max_overlap, 1e-12);
    EXPECT_LT(edmd::deepest_overlap_at(sim, sim.time()), 1e-12);  // an independent O(N²) scan of the final state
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

namespace {

// Kinetic energy ½Σ|v|² of a run at rest, from the velocities alone.
double kinetic_energy(const edmd::Simulation& sim) {
    double sum = 0.0;
    for (int id = 0; id < sim.size(); ++id) sum += edmd::dot(sim.velocity(id), sim.velocity(id));
    return 0.5 * sum;
}

// Steps `sim` to its next collision and returns the energy that collision took (from the
// velocities before and after) and the normal speed g·n before it.
struct Loss {
    double energy = 0.0, normal_speed = 0.0;
    int i = -1, j = -1;
    double time = 0.0;
};

Loss next_collision_loss(edmd::Simulation& sim) {
    std::vector<edmd::Vec3> before(sim.size());
    for (int id = 0; id < sim.size(); ++id) before[id] = sim.velocity(id);
    const double e0 = kinetic_energy(sim);
    edmd::StepResult step{};
    for (int guard = 0; guard < 1000; ++guard) {
        step = sim.step();
        if (step.kind == edmd::EventKind::collision) break;
    }
    if (step.kind != edmd::EventKind::collision) return {};  // i = -1: none within 1000 events
    const double L = sim.dynamics().box_length;
    edmd::Vec3 dr = sim.position_at(step.i, step.time) - sim.position_at(step.j, step.time);
    for (int a = 0; a < 3; ++a) dr[a] -= L * std::round(dr[a] / L);
    const double gn = edmd::dot(before[step.i] - before[step.j], (1.0 / edmd::norm(dr)) * dr);
    return {e0 - kinetic_energy(sim), gn, step.i, step.j, step.time};
}

}  // namespace

// The TC model's edge: sphere 0 hits sphere 1 (neither has collided before, so e applies), and
// sphere 1 then hits sphere 2 after a gap just inside or just outside tc_time. Inside, the second
// collision must be elastic (no energy lost); outside, it loses ¼(1 − e²)(g·n)² with g·n the
// normal speed 1 arrives with, (1 + e)/2. The gaps are tc_time × (1 ∓ 1 %): far beyond
// round-off in the times (1e-15) and close enough that a model acting at a different fraction of
// tc_time (half of it, say) fails one side.
TEST(TcModel, ACollisionJustInsideTcTimeIsElasticAndJustOutsideLosesTheRestitutionsShare) {
    const double e = 0.6, tc = 0.1;
    const double speed = 0.5 * (1.0 + e);  // sphere 1 after the first collision
    for (const double fraction : {0.99, 1.01}) {
        const double gap = fraction * tc;
        edmd::Dynamics d;
        d.box_length = 10.0;
        d.restitution = e;
        d.tc_time = tc;
        // Contact of 0 and 1 at t = 0.5; 1 then covers speed × gap to touch 2.
        edmd::Simulation sim(d, {{2, 5, 5}, {3.5, 5, 5}, {4.5 + speed * gap, 5, 5}}, {{1, 0, 0}, {0, 0, 0}, {0, 0, 0}});
        const Loss first = next_collision_loss(sim);
        ASSERT_EQ(std::min(first.i, first.j), 0);
        ASSERT_EQ(std::max(first.i, first.j), 1);
        // Energies are O(1): round-off ~1e-16; 1e-13 is the tolerance of every comparison here.
        EXPECT_NEAR(first.energy, 0.25 * (1.0 - e * e) * first.normal_speed * first.normal_speed, 1e-13);
        sim.begin_averaging();
        const Loss second = next_collision_loss(sim);
        ASSERT_EQ(std::min(second.i, second.j), 1);
        ASSERT_EQ(std::max(second.i, second.j), 2);
        ASSERT_NEAR(second.time - first.time, gap, 1e-12);
        ASSERT_NEAR(std::fabs(second.normal_speed), speed, 1e-13);
        const double expected = fraction < 1.0 ? 0.0 : 0.25 * (1.0 - e * e) * speed * speed;
        EXPECT_NEAR(second.energy, expected, 1e-13) << "gap " << fraction << " tc_time";
        // The engine's own account of the loss agrees with the velocities.
        EXPECT_NEAR(sim.averages().dissipated, expected, 1e-13) << "gap " << fraction << " tc_time";
    }
}

TEST(Collapse, TcModelLetsTheCollapsingTrioRunOnLosingEnergyOnlyOutsideTcTime) {
    // The collapsing trio (e = 0.05) with tc_time = 1e-3: every collision is checked against the
    // rule, with the times of each sphere's previous collision kept here. A collision is elastic
    // when either sphere collided less than tc_time before, and loses ¼(1 − e²)(g·n)² otherwise.
    const double e = 0.05, tc = 1e-3;
    auto sim = trio(e, tc);
    std::vector<double> last(3, -1e300);
    int elastic = 0, inelastic = 0;
    while (sim.time() < 50.0 && elastic + inelastic < 200) {
        Loss c;
        ASSERT_NO_THROW(c = next_collision_loss(sim));
        if (c.i < 0) break;
        const bool within = c.time - last[c.i] < tc || c.time - last[c.j] < tc;
        const double expected = within ? 0.0 : 0.25 * (1.0 - e * e) * c.normal_speed * c.normal_speed;
        // Energies of O(1): 1e-13 is round-off with a margin.
        EXPECT_NEAR(c.energy, expected, 1e-13) << "collision at t = " << c.time << (within ? " (within tc_time)" : "");
        (within ? elastic : inelastic) += 1;
        last[c.i] = last[c.j] = c.time;
    }
    // The trio is caught in the collapse's shrinking gaps at first, so the TC model must have
    // made some collisions elastic, and the first ones were inelastic.
    EXPECT_GT(elastic, 0);
    EXPECT_GT(inelastic, 0);
    EXPECT_NEAR(sim.momentum().x, 1.0, 1e-12);  // momentum is shared, never lost
    std::printf("collapsing trio with TC: %d elastic, %d inelastic collisions to t = %.1f\n", elastic, inelastic,
                sim.time());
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
    // Round-off only, as for the dense runs above (1e-9 d is where the engine would have stopped).
    EXPECT_EQ(with.counters().overlaps, 0);
    EXPECT_LT(with.counters().max_overlap, 1e-12);
}
