#include "oracle.hpp"

#include <cmath>

#include "kernels.hpp"

namespace edmd {

PredictedCollision brute_force_next_collision(const Simulation& sim) {
    const double now = sim.time();
    const double L = sim.dynamics().box_length;
    const double offset = sim.offset(now);
    const double image_speed = sim.dynamics().shear_rate * L;
    const int n = sim.size();
    std::vector<Vec3> r(n);
    for (int i = 0; i < n; ++i) r[i] = sim.position_at(i, now);
    std::vector<Vec3> v(n);
    for (int i = 0; i < n; ++i) v[i] = sim.velocity(i);
    PredictedCollision best{-1, -1, never};
    double best_tau = never;
    // Contact needs |dr_a + dv_a τ| <= 1 on every axis, so an image with |dr_a| − 1 > |dv_a| τ_best
    // on some axis cannot beat the best found so far: an exact bound that skips most images.
    auto out_of_reach = [&](double dr, double dv) { return std::fabs(dr) - 1.0 > std::fabs(dv) * best_tau; };
    for (int i = 0; i < n; ++i) {
        for (int j = i + 1; j < n; ++j) {
            const Vec3 dv0 = v[j] - v[i];
            for (int sy = -1; sy <= 1; ++sy) {
                const double dy = r[j].y + sy * L - r[i].y;
                const double dvx = dv0.x + sy * image_speed;
                if (out_of_reach(dy, dv0.y)) continue;
                // j's images in the row sy boxes up: x shifted by sy Δ, then every whole box in x.
                double xj = r[j].x + sy * offset;
                xj -= L * std::floor(xj / L);
                for (int sx = -1; sx <= 1; ++sx) {
                    const double dx = xj + sx * L - r[i].x;
                    if (out_of_reach(dx, dvx)) continue;
                    for (int sz = -1; sz <= 1; ++sz) {
                        const double dz = r[j].z + sz * L - r[i].z;
                        if (out_of_reach(dz, dv0.z)) continue;
                        const double tau = predict_collision({dx, dy, dz}, {dvx, dv0.y, dv0.z});
                        if (tau < best_tau) {
                            best_tau = tau;
                            best = {i, j, now + tau};
                        }
                    }
                }
            }
        }
    }
    return best;
}

double deepest_overlap_at(const Simulation& sim, double t) {
    const common::PeriodicBox box = {sim.dynamics().box_length, sim.offset(t)};
    double deepest = 0.0;
    for (int i = 0; i < sim.size(); ++i) {
        const Vec3 ri = sim.position_at(i, t);
        for (int j = i + 1; j < sim.size(); ++j) {
            const Vec3 rj = sim.position_at(j, t);
            const common::Separation d = common::nearest_image(ri.x - rj.x, ri.y - rj.y, ri.z - rj.z, box);
            const double distance2 = d.x * d.x + d.y * d.y + d.z * d.z;
            if (distance2 < 1.0) deepest = std::max(deepest, 1.0 - std::sqrt(distance2));
        }
    }
    return deepest;
}

}  // namespace edmd
