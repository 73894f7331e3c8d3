// The pure physics of two smooth hard spheres of diameter 1 and mass 1: when they meet, and what
// a collision does to them. Free functions with no state, unit-tested on hand-made cases.
#pragma once

#include <cmath>
#include <limits>

#include "vec3.hpp"

namespace edmd {

inline constexpr double never = std::numeric_limits<double>::infinity();

// The cheap half of the prediction, with b = dr·dv and c = |dr|² − 1: false when the pair recedes
// (b >= 0) or cannot meet before the horizon. Evaluated without short-circuit, so that it costs
// at most one branch, or none where its result is summed (the scans' prefilter, simulation.cpp).
inline bool may_meet_before(double b, double c, double horizon) { return (b < 0.0) & (c < -2.0 * b * horizon); }

// Time until |dr + dv t| = 1 (contact of unit spheres), dr = r_j - r_i and dv = v_j - v_i taken at
// the same instant; `never` when the pair is receding or misses. Round-off rule (docs/design.md): an
// approaching pair that already overlaps collides now (returns 0); a receding pair never collides,
// overlapping or not. The root is taken in the cancellation-free form c / (-b + sqrt(b^2 - a c)).
// With a `horizon`, pairs that cannot meet before it return `never` early: the root is at least
// c / (-2b), so c >= -2b * horizon rules the pair out without a square root. The answer for any
// pair that meets before the horizon is unchanged, bit for bit.
inline double predict_collision(Vec3 dr, Vec3 dv, double horizon = never) {
    const double b = dot(dr, dv);
    const double c = dot(dr, dr) - 1.0;
    // A single branch, nearly always taken, which the processor predicts well (two data-dependent
    // branches mispredict about half the time).
    if (!may_meet_before(b, c, horizon)) return never;
    if (c <= 0.0) return 0.0;  // touching or overlapping while approaching: collide at once
    const double a = dot(dv, dv);
    const double discriminant = b * b - a * c;
    if (discriminant <= 0.0) return never;  // closest approach stays beyond contact
    return c / (-b + std::sqrt(discriminant));
}

// The result of one collision: the velocity change of sphere i (sphere j gets the opposite), the
// kinetic energy lost, and the normal relative velocity before the collision.
struct CollisionOutcome {
    Vec3 delta_v_i;
    double energy_lost = 0.0;
    double normal_speed = 0.0;  // g·n, negative for an approaching pair
};

// Smooth-sphere collision with normal restitution e (docs/design.md): n = unit vector from j to i,
// g = v_i - v_j, v_i' = v_i - ½(1+e)(g·n) n, v_j' = v_j + ½(1+e)(g·n) n, energy lost ¼(1-e²)(g·n)².
// `separation` is r_i - r_j at contact (its length is 1 up to round-off; it is normalised here).
inline CollisionOutcome resolve_collision(double restitution, Vec3 separation, Vec3 relative_velocity) {
    const Vec3 n = (1.0 / norm(separation)) * separation;
    const double gn = dot(relative_velocity, n);
    CollisionOutcome out;
    out.normal_speed = gn;
    out.delta_v_i = (-0.5 * (1.0 + restitution) * gn) * n;
    out.energy_lost = 0.25 * (1.0 - restitution * restitution) * gn * gn;
    return out;
}

}  // namespace edmd
