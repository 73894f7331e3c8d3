// The engine against a reference written from first principles (independent_oracle.hpp): after
// every collision, the next one the engine executes must be the earliest contact found by
// bisection over every pair and every periodic and Lees–Edwards copy; and the velocities it leaves
// must be those of the collision rule worked by hand, v_i' = v_i − ½(1+e)(g·n)n.
// (test_oracle.cpp checks the fast path against the engine's own brute-force predictor, which
// shares predict_collision and the offset with it; this one shares nothing.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <ostream>
#include <string>

#include "helpers.hpp"
#include "independent_oracle.hpp"

namespace {

struct Case {
    double phi, restitution, shear_rate;
    const char* neighbours;
};

void PrintTo(const Case& c, std::ostream* os) {
    *os << "phi " << c.phi << ", e " << c.restitution << ", shear rate " << c.shear_rate << ", " << c.neighbours;
}

class IndependentOracle : public ::testing::TestWithParam<Case> {};

TEST_P(IndependentOracle, NextCollisionAndPostCollisionVelocitiesMatchTheHandComputation) {
    const Case p = GetParam();
    const int n = 108;
    edmd::RunConfig config = test::make_config(n, p.phi, p.restitution, p.shear_rate, 7);
    config.neighbours = p.neighbours;
    auto sim = test::make_simulation(config);
    sim.run_collisions(20 * n);  // leave the lattice first (cheaper without the O(N²) reference)
    const double L = sim.dynamics().box_length, e = p.restitution;
    std::vector<edmd::Vec3> r(n), v(n);
    int collisions = 0, across_boundary = 0;
    double worst_velocity = 0.0, worst_time = 0.0;
    for (int c = 0; c < 1000; ++c) {
        const double now = sim.time();
        for (int id = 0; id < n; ++id) {
            r[id] = sim.position_at(id, now);
            v[id] = sim.velocity(id);
        }
        const test::ReferenceCollision expected = test::reference_next_collision(r, v, L, p.shear_rate, now);
        // Step to the next collision; velocities change only there and at Lees–Edwards crossings
        // (v_x by ∓γ̇L), so `v` is kept current for the spheres an event touched.
        edmd::StepResult step;
        for (int guard = 0; guard < 100000; ++guard) {
            step = sim.step();
            if (step.kind == edmd::EventKind::collision) break;
            if (step.i >= 0) v[step.i] = sim.velocity(step.i);
        }
        ASSERT_EQ(step.kind, edmd::EventKind::collision);
        ++collisions;
        const int lo = std::min(step.i, step.j), hi = std::max(step.i, step.j);
        ASSERT_EQ(lo, expected.i) << "collision " << c << ": engine (" << lo << "," << hi << "), reference ("
                                  << expected.i << "," << expected.j << ")";
        ASSERT_EQ(hi, expected.j) << "collision " << c;
        // Bisection pins the contact to the last bit of τ; the engine's closed-form root and its
        // moving time origin carry ~1e-15 relative: 1e-10 (absolute, t ~ 10) is far outside both
        // and far inside any wrong contact (a gap of 1e-6 d at unit speed is 1e-6 τ).
        worst_time = std::max(worst_time, std::fabs(step.time - expected.time));
        ASSERT_NEAR(step.time, expected.time, 1e-10 * std::max(1.0, step.time)) << "collision " << c;
        // The rule by hand, from the pre-collision velocities and the contact positions.
        const double t = step.time;
        const test::PairImage pair =
            test::nearest_image(sim.position_at(lo, t), v[lo], sim.position_at(hi, t), v[hi], L, p.shear_rate, t);
        if (std::fabs(pair.dr.y - (sim.position_at(lo, t).y - sim.position_at(hi, t).y)) > 1.0) ++across_boundary;
        // At contact |dr| = 1 up to the engine's round-off (overlaps are counted beyond 1e-12 d).
        EXPECT_NEAR(edmd::norm(pair.dr), 1.0, 1e-9) << "collision " << c;
        const test::HandCollision h = test::hand_collision(e, pair, v[lo], v[hi]);
        ASSERT_LT(h.normal_speed, 0.0) << "an executed collision must approach";
        const edmd::Vec3 wi = sim.velocity(lo) - h.vi, wj = sim.velocity(hi) - h.vj;
        worst_velocity = std::max({worst_velocity, edmd::norm(wi), edmd::norm(wj)});
        // Velocities are O(1) (O(γ̇L) across the boundary): their round-off is ~1e-15; 1e-11 allows
        // the contact normal's error at a 1e-12 d overlap. A restitution off by 1 % moves them by
        // ~1e-2 |g·n|.
        ASSERT_LT(edmd::norm(wi), 1e-11 * std::max(1.0, edmd::norm(h.vi))) << "collision " << c << ", sphere " << lo;
        ASSERT_LT(edmd::norm(wj), 1e-11 * std::max(1.0, edmd::norm(h.vj))) << "collision " << c << ", sphere " << hi;
    }
    EXPECT_EQ(collisions, 1000);
    if (p.shear_rate > 0) {
        EXPECT_GT(across_boundary, 20) << "the sheared case must collide across the Lees–Edwards boundary";
    }
    std::printf("phi %.2f e %.2f shear %.1f (%s): worst time %.3g, worst velocity %.3g, %d across the boundary\n", p.phi,
                e, p.shear_rate, p.neighbours, worst_time, worst_velocity, across_boundary);
}

INSTANTIATE_TEST_SUITE_P(RestAndShear, IndependentOracle,
                         ::testing::Values(Case{0.30, 0.9, 0.0, "cells"}, Case{0.50, 0.8, 0.0, "lists"},
                                           Case{0.45, 0.9, 1.0, "cells"}, Case{0.30, 1.0, 2.0, "cells"}),
                         [](const ::testing::TestParamInfo<Case>& info) {
                             // e.g. phi30_e90_shear0_cells: readable, and the same in every build
                             const Case& c = info.param;
                             return "phi" + std::to_string(std::lround(100 * c.phi)) + "_e" +
                                    std::to_string(std::lround(100 * c.restitution)) + "_shear" +
                                    std::to_string(std::lround(c.shear_rate)) + "_" + c.neighbours;
                         });

}  // namespace
