// The physics of a free sphere under a uniform acceleration (gravity) against what does not move:
// a fixed sphere of the same diameter (a rough wall's bead), a cell face. Two free
// spheres under one gravity keep a linear relative motion (kernels.hpp serves them); a free sphere
// against a fixed one moves on a parabola, and their contact is a root of a quartic. Free
// functions without state, checked against a brute-force search in tests/test_wall_kernels.cpp.
//
// The quartic is solved by bracketing, never by a closed formula: f(t) = |r(t)|² − 1 with
// r(t) = d + v t + ½ a t² has the cubic derivative f'(t) = 2 r·ṙ, whose real roots (at most three)
// cut [0, horizon] into stretches on which f is monotonic; the first stretch on which f falls from
// above zero to zero or below holds the contact, which bisection then finds to the last bit. No
// root is lost to round-off in the quartic's coefficients, and a grazing pass (f touching zero
// from above) is no contact, as for two free spheres.
#pragma once

#include <gsl/gsl_poly.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "kernels.hpp"
#include "vec3.hpp"

namespace edmd {

// Where a sphere that starts at d with velocity v and acceleration a is after time t.
inline Vec3 accelerated_position(Vec3 d, Vec3 v, Vec3 a, double t) { return d + t * v + (0.5 * t * t) * a; }

// The first time in [0, horizon) at which a sphere at d (relative to the fixed sphere's centre),
// with velocity v and acceleration a, touches it while approaching (|r| = 1, r·ṙ < 0); `never` if
// none. The round-off rule of predict_collision: touching or overlapping while approaching is a
// contact now (0); receding is never one.
inline double predict_fixed_contact(Vec3 d, Vec3 v, Vec3 a, double horizon) {
    auto gap = [&](double t) {  // f(t) = |r(t)|² − 1
        const Vec3 r = accelerated_position(d, v, a, t);
        return dot(r, r) - 1.0;
    };
    auto approach = [&](double t) {  // f'(t) / 2 = r·ṙ
        return dot(accelerated_position(d, v, a, t), v + t * a);
    };
    const bool touching = gap(0.0) <= 0.0;
    if (touching && approach(0.0) < 0.0) return 0.0;
    if (!(horizon > 0.0)) return never;
    // The ends of the stretches of monotonic f: 0, the real roots in (0, horizon) of
    // r·ṙ = c3 t³ + c2 t² + c1 t + c0, and the horizon.
    const double c3 = 0.5 * dot(a, a), c2 = 1.5 * dot(a, v), c1 = dot(v, v) + dot(a, d), c0 = dot(d, v);
    double roots[3];
    int found = 0;
    if (c3 > 0.0) {
        found = gsl_poly_solve_cubic(c2 / c3, c1 / c3, c0 / c3, &roots[0], &roots[1], &roots[2]);
        // Under weak gravity the monic coefficients are large and a small root loses digits to
        // cancellation: two Newton steps on the cubic itself restore them.
        for (int k = 0; k < found; ++k)
            for (int step = 0; step < 2; ++step) {
                const double t = roots[k], slope = (3 * c3 * t + 2 * c2) * t + c1;
                if (slope != 0.0) roots[k] = t - (((c3 * t + c2) * t + c1) * t + c0) / slope;
            }
    } else if (c1 != 0.0) {
        roots[found++] = -c0 / c1;  // no acceleration: r·ṙ = c1 t + c0
    }
    for (int k = 1; k < found; ++k)  // at most three: in order by exchanges
        for (int m = k; m > 0 && roots[m] < roots[m - 1]; --m) std::swap(roots[m], roots[m - 1]);
    std::array<double, 5> ends{};
    int count = 1;  // ends[0] = 0
    for (int k = 0; k < found; ++k)
        if (roots[k] > 0.0 && roots[k] < horizon) ends[count++] = roots[k];
    // An unbounded horizon ends at the first doubling of time past every critical point at which
    // the sphere is clear and receding, for good.
    double last = horizon;
    if (!std::isfinite(last)) {
        last = std::max(1.0, 2.0 * ends[count - 1]);
        while (last < 1e15 && !(gap(last) > 3.0 && approach(last) > 0.0)) last *= 2.0;
    }
    const int critical = count - 1;  // ends[1 .. critical] are roots of r·ṙ
    ends[count++] = last;
    int first = 0;
    if (touching) {
        // Touching and not approaching now. If f falls on the first stretch (r·ṙ = 0 at once, then
        // negative: a sphere at rest on another under gravity), the contact is now. If it rises
        // (just after a bounce) but is still not above zero where the stretch ends, the
        // acceleration turned the sphere back before it was clear: that is the contact. Otherwise
        // the search starts after the first stretch.
        if (approach(0.5 * ends[1]) < 0.0) return 0.0;
        if (!(gap(ends[1]) > 0.0)) return critical >= 1 && ends[1] < horizon ? ends[1] : never;
        first = 1;
    }
    for (int k = first; k + 1 < count; ++k) {
        double lo = ends[k], hi = ends[k + 1];
        if (!(gap(lo) > 0.0) || !(gap(hi) <= 0.0)) continue;  // f does not fall through zero here
        // f falls through zero on [lo, hi], monotonically: bisect until the interval stops shrinking.
        for (int step = 0; step < 200; ++step) {
            const double mid = 0.5 * (lo + hi);
            if (mid <= lo || mid >= hi) break;
            (gap(mid) > 0.0 ? lo : hi) = mid;
        }
        return hi < horizon ? hi : never;
    }
    return never;
}

// A collision with a sphere that does not move (infinite mass): the normal velocity is reversed
// and scaled by e, v' = v − (1 + e)(v·n) n with n the unit vector from the fixed centre to the free
// one. Returns the kinetic energy lost, ½(1 − e²)(v·n)²; `impulse` gets the momentum the fixed
// sphere takes, (1 + e)(v·n) n (its x component is the rough wall's shear force, summed).
inline double resolve_fixed_collision(double restitution, Vec3 separation, Vec3& velocity, Vec3& impulse) {
    const Vec3 n = (1.0 / norm(separation)) * separation;
    const double vn = dot(velocity, n);
    impulse = ((1.0 + restitution) * vn) * n;
    velocity -= impulse;
    return 0.5 * (1.0 - restitution * restitution) * vn * vn;
}

// The first t >= 0 at which a coordinate x0 + v t + ½ a t² passes `level` moving in `direction`
// (±1): a cell face, from inside the cell towards it. `never` if it does not. Roots in the
// cancellation-free form (Numerical Recipes 5.6). A coordinate at or past the level (by round-off)
// crosses now when it moves on, or starts to (at rest, accelerated outward), or when its parabola
// never comes back to the level: it has left, and a crossing found later would never come.
inline double face_crossing_time(double x0, double v, double a, double level, int direction) {
    const double gap = level - x0;
    const bool at_or_past = direction * gap <= 0.0;
    if (at_or_past && (direction * v > 0.0 || (v == 0.0 && direction * a > 0.0))) return 0.0;
    double best = never;
    auto accept = [&](double t) {
        if (t >= 0.0 && direction * (v + a * t) > 0.0 && t < best) best = t;
    };
    if (a == 0.0) {
        if (v != 0.0) accept(std::max(0.0, gap / v));
        return best;
    }
    const double discriminant = v * v + 2.0 * a * gap;
    if (discriminant < 0.0) return at_or_past ? 0.0 : never;
    const double q = -0.5 * (v + std::copysign(std::sqrt(discriminant), v));
    accept(q / (0.5 * a));
    if (q != 0.0) accept(-gap / q);
    return best;
}

}  // namespace edmd
