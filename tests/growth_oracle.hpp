// A brute-force Lubachevsky–Stillinger growth, the oracle of the engine's cell-list growth
// (engine/compressed_start.cpp): one global clock, every pair looked at for every event (O(N²)),
// every sphere moved at every event. Slow on purpose, and so short that it can be read at a glance.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "vec3.hpp"

namespace test {

struct OracleGrowth {
    std::vector<edmd::Vec3> positions;  // in [0, L)³
    std::int64_t collisions = 0;
};

// Spheres of diameter sigma0 + rate t from t = 0 until the diameter is sigma_end; each contact
// reverses the normal relative velocity in the frame of the growing contact (u → 2 rate − u); the
// velocities are scaled back to `temperature` whenever ½ Σ v² exceeds 1.25 × 3/2 (N − 1) T.
inline OracleGrowth grow_by_brute_force(std::vector<edmd::Vec3> r, std::vector<edmd::Vec3> v, double box,
                                        double sigma0, double rate, double sigma_end, double temperature) {
    const int n = static_cast<int>(r.size());
    const double target = 1.5 * (n - 1) * temperature;
    auto nearest = [box](edmd::Vec3 d) {
        for (int a = 0; a < 3; ++a) d[a] -= box * std::round(d[a] / box);
        return d;
    };
    const double t_end = (sigma_end - sigma0) / rate;
    double t = 0.0;
    OracleGrowth out;
    while (true) {
        // The earliest s > 0 with |dr + dv s| = σ + rate s, over all pairs.
        double first = t_end - t;
        int pi = -1, pj = -1;
        const double sigma = sigma0 + rate * t;
        for (int i = 0; i < n; ++i)
            for (int j = i + 1; j < n; ++j) {
                const edmd::Vec3 dr = nearest(r[i] - r[j]), dv = v[i] - v[j];
                const double A = edmd::dot(dv, dv) - rate * rate;
                const double B = edmd::dot(dr, dv) - sigma * rate;
                const double C = edmd::dot(dr, dr) - sigma * sigma;
                if (B >= 0.0 && A >= 0.0) continue;  // separating faster than the contact grows
                const double D = B * B - A * C;
                if (D < 0.0) continue;
                // With C ≥ 0 (no overlap, up to round-off) the first root at s ≥ 0 is (−B − √D)/A
                // both for A > 0 (B < 0: two positive roots) and for A < 0 (one root each side of 0).
                const double s = std::max(0.0, A == 0.0 ? -C / (2.0 * B) : (-B - std::sqrt(D)) / A);
                if (s < first) {
                    first = s;
                    pi = i;
                    pj = j;
                }
            }
        for (int i = 0; i < n; ++i) r[i] += first * v[i];
        t += first;
        if (pi < 0) break;
        const edmd::Vec3 dr = nearest(r[pi] - r[pj]);
        const edmd::Vec3 normal = (1.0 / edmd::norm(dr)) * dr;
        const double u = edmd::dot(v[pi] - v[pj], normal);
        v[pi] += (rate - u) * normal;
        v[pj] -= (rate - u) * normal;
        ++out.collisions;
        double energy = 0.0;
        for (const auto& vi : v) energy += 0.5 * edmd::dot(vi, vi);
        if (energy > 1.25 * target)
            for (auto& vi : v) vi = std::sqrt(target / energy) * vi;
    }
    for (auto& p : r)
        for (int a = 0; a < 3; ++a) p[a] -= box * std::floor(p[a] / box);
    out.positions = r;
    return out;
}

}  // namespace test
