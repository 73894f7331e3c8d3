// The wall scene's kernels (engine/wall_kernels.hpp): a free sphere under gravity against a fixed
// sphere, a flat wall or a cell face, on hand-made cases with answers by hand and against a brute
// force search over time on random cases, grazing ones included.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "wall_kernels.hpp"

namespace {

using edmd::Vec3;

double gap(Vec3 d, Vec3 v, Vec3 a, double t) {
    const Vec3 r = edmd::accelerated_position(d, v, a, t);
    return edmd::dot(r, r) - 1.0;
}

TEST(WallKernels, ASphereFallingOntoAFixedOneTouchesItWhenItHasFallenItsHeight) {
    // From 3 d above (along x, gravity -x) at rest: 3 - t^2/2 = 1 at t = 2.
    EXPECT_NEAR(edmd::predict_fixed_contact({3, 0, 0}, {0, 0, 0}, {-1, 0, 0}, 10.0), 2.0, 1e-14);
    // Thrown up at 1 d/tau from 2 d: 2 + t - t^2/2 = 1 at t = 1 + sqrt(3).
    EXPECT_NEAR(edmd::predict_fixed_contact({2, 0, 0}, {1, 0, 0}, {-1, 0, 0}, 10.0), 1.0 + std::sqrt(3.0), 1e-14);
    // Not before the horizon.
    EXPECT_EQ(edmd::predict_fixed_contact({3, 0, 0}, {0, 0, 0}, {-1, 0, 0}, 1.9), edmd::never);
    // Without gravity it is the free pair's answer.
    EXPECT_NEAR(edmd::predict_fixed_contact({3, 0.5, 0}, {-1, 0, 0}, {0, 0, 0}, 10.0),
                edmd::predict_collision({3, 0.5, 0}, {-1, 0, 0}), 1e-14);
    // Passing beside it, 1.5 d off the line of fall: never.
    EXPECT_EQ(edmd::predict_fixed_contact({3, 1.5, 0}, {0, 0, 0}, {-1, 0, 0}, 100.0), edmd::never);
}

TEST(WallKernels, TouchingSpheresFollowTheRoundOffRule) {
    // Resting on top under gravity: the contact is now (else it sinks in).
    EXPECT_EQ(edmd::predict_fixed_contact({1, 0, 0}, {0, 0, 0}, {-1, 0, 0}, 10.0), 0.0);
    // Touching, at rest and without gravity, for ever: never (not a contact at the end of time).
    EXPECT_EQ(edmd::predict_fixed_contact({1, 0, 0}, {0, 0, 0}, {0, 0, 0}, edmd::never), edmd::never);
    // Touching and approaching: now. Touching and receding without gravity: never.
    EXPECT_EQ(edmd::predict_fixed_contact({1, 0, 0}, {-0.1, 0, 0}, {0, 0, 0}, 10.0), 0.0);
    EXPECT_EQ(edmd::predict_fixed_contact({1, 0, 0}, {0.1, 0, 0}, {0, 0, 0}, 10.0), edmd::never);
    // Bounced up at 0.1 d/tau: back after 2 v / g = 0.2 (the parabola's return to contact).
    EXPECT_NEAR(edmd::predict_fixed_contact({1, 0, 0}, {0.1, 0, 0}, {-1, 0, 0}, 10.0), 0.2, 1e-9);
    // Overlapping by round-off and receding so slowly that gravity turns it back before it is
    // clear: the contact is where it turns, at v / g.
    const double v = 1e-12;
    const double t = edmd::predict_fixed_contact({1.0 - 1e-15, 0, 0}, {v, 0, 0}, {-1, 0, 0}, 10.0);
    EXPECT_LE(t, 3e-12);
    EXPECT_GE(t, 0.0);
}

TEST(WallKernels, RandomPassesAgreeWithABruteForceSearch) {
    std::mt19937_64 rng(20261221);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    constexpr int cases = 3000, steps = 20000;
    int contacts = 0, grazing = 0;
    for (int c = 0; c < cases; ++c) {
        Vec3 d = {unit(rng), unit(rng), unit(rng)};
        d = ((1.05 + 0.75 * (unit(rng) + 1.0)) / edmd::norm(d)) * d;  // 1.05 .. 2.55 d away
        // Aimed at the fixed sphere with an impact parameter b of 0 .. 1.2 d (b near 1: grazing),
        // or in a random direction.
        Vec3 v = {2 * unit(rng), 2 * unit(rng), 2 * unit(rng)};
        if (c % 2 == 0) {
            const Vec3 toward = (-1.0 / edmd::norm(d)) * d;
            Vec3 side = v - edmd::dot(v, toward) * toward;
            side = (1.0 / edmd::norm(side)) * side;
            const double b = 0.6 * (unit(rng) + 1.0), reach = edmd::norm(d);
            const Vec3 aim = reach * toward + b * side;  // from the sphere to a point b off the centre
            v = (1.5 / edmd::norm(aim)) * aim;
        }
        const Vec3 a = {3 * unit(rng), 0.2 * unit(rng), 0.2 * unit(rng)};
        const double horizon = 2.0;
        const double t = edmd::predict_fixed_contact(d, v, a, horizon);
        // The brute force: f on a fine grid. No grid point before the answer may be inside the
        // fixed sphere (by more than round-off), and none at all when the answer is `never`.
        const double limit = std::isfinite(t) ? t : horizon;
        double deepest = 0.0;
        for (int k = 0; k <= steps; ++k) {
            const double s = limit * k / steps;
            if (s < limit) deepest = std::min(deepest, gap(d, v, a, s));
        }
        EXPECT_GT(deepest, -1e-12) << "case " << c << ": a contact before t = " << t;
        if (!std::isfinite(t)) continue;
        ++contacts;
        // At the answer the spheres touch (to round-off) and do not recede.
        EXPECT_NEAR(gap(d, v, a, t), 0.0, 1e-12) << "case " << c;
        const Vec3 r = edmd::accelerated_position(d, v, a, t);
        const double approach = edmd::dot(r, v + t * a);
        EXPECT_LE(approach, 1e-9) << "case " << c;
        if (approach > -0.05 * edmd::norm(v)) ++grazing;  // meeting at a glancing angle
    }
    // The cases cover contacts, misses and near-grazing contacts alike.
    EXPECT_GT(contacts, cases / 5);
    EXPECT_LT(contacts, cases - cases / 5);
    EXPECT_GT(grazing, 0);
}

TEST(WallKernels, TangentialPassesAreNoContactAndAHairCloserIsOne) {
    // A straight pass at exactly 1 d: f touches zero without falling through.
    const double t_tangent = edmd::predict_fixed_contact({-3, 1, 0}, {1, 0, 0}, {0, 0, 0}, 10.0);
    if (std::isfinite(t_tangent)) {
        EXPECT_NEAR(t_tangent, 3.0, 1e-6);
    }
    // 1e-9 d closer: a contact just before the closest approach, sqrt(2e-9) earlier.
    const double t = edmd::predict_fixed_contact({-3, 1 - 1e-9, 0}, {1, 0, 0}, {0, 0, 0}, 10.0);
    EXPECT_NEAR(t, 3.0 - std::sqrt(2e-9), 1e-7);
    // Under gravity, the apex of a parabola grazing the fixed sphere's top: thrown up from below
    // the side, it reaches y = 1 exactly at x = 0 (apex); 1e-9 lower, a contact.
    const double up = 1.0;  // v_y at the start; apex after 1 tau, at height 1/2 above the start
    EXPECT_TRUE(std::isfinite(edmd::predict_fixed_contact({-1, 0.5 - 1e-9, 0}, {1, up, 0}, {0, -1, 0}, 10.0)));
}

TEST(WallKernels, AFixedSphereReversesTheNormalVelocityAndTakesTheImpulse) {
    Vec3 velocity = {-2, 1, 0.5}, impulse{};
    const Vec3 before = velocity;
    const double lost = edmd::resolve_fixed_collision(0.9, {1, 0, 0}, velocity, impulse);
    EXPECT_NEAR(velocity.x, 1.8, 1e-15);  // -e v_n
    EXPECT_EQ(velocity.y, 1.0);           // tangential unchanged (smooth spheres)
    EXPECT_EQ(velocity.z, 0.5);
    EXPECT_NEAR(impulse.x, -3.8, 1e-15);  // momentum given to the wall: v - v'
    EXPECT_NEAR(lost, 0.5 * (1 - 0.81) * 4.0, 1e-15);
    EXPECT_NEAR(0.5 * edmd::dot(before, before) - 0.5 * edmd::dot(velocity, velocity), lost, 1e-14);
}

TEST(WallKernels, ACoordinateUnderGravityReachesAFaceAtTheRightRoot) {
    // x = t - t^2/2: reaches 0.4 (moving up) at 1 - sqrt(0.2), never 0.6 (the apex is 0.5), -0.5
    // (moving down) on the way back at 1 + sqrt(2).
    EXPECT_NEAR(edmd::face_crossing_time(0, 1, -1, 0.4, 1), 1 - std::sqrt(0.2), 1e-15);
    EXPECT_EQ(edmd::face_crossing_time(0, 1, -1, 0.6, 1), edmd::never);
    EXPECT_NEAR(edmd::face_crossing_time(0, 1, -1, -0.5, -1), 1 + std::sqrt(2.0), 1e-14);
    // Without acceleration, linear; behind a receding coordinate, never.
    EXPECT_NEAR(edmd::face_crossing_time(1, -2, 0, 0, -1), 0.5, 1e-15);
    EXPECT_EQ(edmd::face_crossing_time(1, 2, 0, 0, -1), edmd::never);
    // A tiny time under strong gravity: the cancellation-free root keeps its digits.
    EXPECT_NEAR(edmd::face_crossing_time(0, 1e3, -1, 1e-6, 1), 1e-9, 1e-21);
    // Just past a face by round-off: moving on, or at rest and accelerated outward, it crosses now;
    // turning back short of the face (its parabola never returns to it), it has left: now too;
    // moving back in with nothing to turn it, never.
    EXPECT_EQ(edmd::face_crossing_time(1.0 + 1e-15, 0.5, 0.0, 1.0, 1), 0.0);
    EXPECT_EQ(edmd::face_crossing_time(1.0, 0.0, 1.0, 1.0, 1), 0.0);
    EXPECT_EQ(edmd::face_crossing_time(1.0 + 1e-12, -1e-7, 1.0, 1.0, 1), 0.0);
    EXPECT_EQ(edmd::face_crossing_time(1.0 + 1e-15, -0.5, 0.0, 1.0, 1), edmd::never);
    // Entering through a face it just crossed, it does not cross it again at once.
    EXPECT_EQ(edmd::face_crossing_time(1.0, 0.5, 0.0, 1.0, -1), edmd::never);
}

}  // namespace
