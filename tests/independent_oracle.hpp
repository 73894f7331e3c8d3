// An independent reference for the engine's collisions, written from first principles and
// sharing none of its code: not predict_collision, not the engine's Lees–Edwards offset, not its
// minimum-image rule. Only the public state (positions at a time, velocities) is read.
//
// Lees–Edwards (x flow, y gradient): the copy of sphere j one box up (s = +1) or down (s = −1)
// sits at r_j + (s Δ(t) + k L, s L, m L) and moves with v_j + (s γ̇ L, 0, 0), where
// Δ(t) = γ̇ L t is the accumulated offset of the boundary since t = 0 (any whole number of boxes
// may be taken off it, which only renames k).
#pragma once

#include <cmath>
#include <limits>
#include <vector>

#include "vec3.hpp"

namespace test {

struct PairImage {
    edmd::Vec3 dr;  // r_i − (image of r_j) at the reference time
    edmd::Vec3 dv;  // v_i − (velocity of that image)
};

// The periodic image of j nearest to i at time t, and its relative motion.
inline PairImage nearest_image(edmd::Vec3 ri, edmd::Vec3 vi, edmd::Vec3 rj, edmd::Vec3 vj, double L, double shear_rate,
                               double t) {
    double dy = ri.y - rj.y;
    const double s = std::round(dy / L);  // how many boxes up the chosen copy of j sits
    dy -= s * L;
    double dx = ri.x - rj.x - s * std::fmod(shear_rate * L * t, L);
    dx -= L * std::round(dx / L);
    double dz = ri.z - rj.z;
    dz -= L * std::round(dz / L);
    return {{dx, dy, dz}, {vi.x - vj.x - s * shear_rate * L, vi.y - vj.y, vi.z - vj.z}};
}

// The first time τ >= 0 after the reference time at which |dr + dv τ| = 1 for an approaching
// pair, by bisection on |r(τ)| − 1 (infinity when the copies never touch). Before the distance's
// minimum the distance falls monotonically, so one sign change brackets the contact.
inline double contact_by_bisection(edmd::Vec3 dr, edmd::Vec3 dv) {
    const double inf = std::numeric_limits<double>::infinity();
    auto distance = [&](double tau) { return edmd::norm(dr + tau * dv) - 1.0; };
    const double speed2 = edmd::dot(dv, dv);
    if (speed2 == 0.0) return inf;
    const double closest = -edmd::dot(dr, dv) / speed2;  // time of the smallest distance
    if (closest <= 0.0) return inf;                      // receding
    if (distance(closest) > 0.0) return inf;             // passes by
    double lo = 0.0, hi = closest;
    if (distance(lo) <= 0.0) return 0.0;  // already touching while approaching
    for (int k = 0; k < 200 && hi - lo > 0.0; ++k) {
        const double mid = 0.5 * (lo + hi);
        if (mid == lo || mid == hi) break;
        (distance(mid) > 0.0 ? lo : hi) = mid;
    }
    return hi;
}

struct ReferenceCollision {
    int i = -1, j = -1;  // i < j
    double time = std::numeric_limits<double>::infinity();
};

// Every pair, every copy of j within one box in each direction (3³ copies around the nearest in x
// and z, and the rows s = −1, 0, 1 in y): the earliest contact after time t.
inline ReferenceCollision reference_next_collision(const std::vector<edmd::Vec3>& r, const std::vector<edmd::Vec3>& v,
                                                   double L, double shear_rate, double t) {
    ReferenceCollision best;
    const int n = static_cast<int>(r.size());
    const double offset = std::fmod(shear_rate * L * t, L);
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j)
            for (int s = -1; s <= 1; ++s) {
                const double dy = r[i].y - (r[j].y + s * L);
                double dx0 = r[i].x - (r[j].x + s * offset);
                dx0 -= L * std::round(dx0 / L);
                double dz0 = r[i].z - r[j].z;
                dz0 -= L * std::round(dz0 / L);
                const edmd::Vec3 dv{v[i].x - v[j].x - s * shear_rate * L, v[i].y - v[j].y, v[i].z - v[j].z};
                for (int kx = -1; kx <= 1; ++kx)
                    for (int kz = -1; kz <= 1; ++kz) {
                        const double tau = contact_by_bisection({dx0 + kx * L, dy, dz0 + kz * L}, dv);
                        if (t + tau < best.time) best = {i, j, t + tau};
                    }
            }
    return best;
}

// The smooth-sphere collision rule worked by hand: n the unit vector from j to i at contact,
// g = v_i − v_j, v_i' = v_i − ½(1+e)(g·n) n, v_j' = v_j + ½(1+e)(g·n) n.
struct HandCollision {
    edmd::Vec3 vi, vj;
    double normal_speed = 0.0;  // g·n before
};

inline HandCollision hand_collision(double e, const PairImage& p, edmd::Vec3 vi, edmd::Vec3 vj) {
    const edmd::Vec3 n = (1.0 / edmd::norm(p.dr)) * p.dr;
    const double gn = edmd::dot(p.dv, n);
    const edmd::Vec3 dv = (0.5 * (1.0 + e) * gn) * n;
    return {vi - dv, vj + dv, gn};
}

}  // namespace test

#include "simulation.hpp"

namespace test {

// One executed collision seen from outside the engine: the pair's nearest image and relative
// velocity just before it (its g·n gives the loss the rule prescribes), and the velocity change
// of sphere i (the momentum it received; j received the opposite).
struct WatchedCollision {
    int i = -1, j = -1;
    double time = 0.0;
    PairImage before;
    edmd::Vec3 delta_v_i;
    double normal_speed() const { return edmd::dot(before.dv, (1.0 / edmd::norm(before.dr)) * before.dr); }
};

// Steps a simulation while keeping the velocities every sphere had before its latest event, so
// that each collision can be recomputed from the public state alone.
class CollisionWatcher {
public:
    explicit CollisionWatcher(const edmd::Simulation& sim) : v_(sim.size()) {
        for (int id = 0; id < sim.size(); ++id) v_[id] = sim.velocity(id);
    }
    // One event; true (and `out` filled) when it was an executed collision.
    bool step(edmd::Simulation& sim, WatchedCollision& out) {
        const std::int64_t collisions = sim.counters().collisions;
        const edmd::StepResult s = sim.step();
        if (s.kind == edmd::EventKind::collision && sim.counters().collisions > collisions) {
            const double L = sim.dynamics().box_length, shear_rate = sim.dynamics().shear_rate;
            out.i = s.i;
            out.j = s.j;
            out.time = s.time;
            out.before = nearest_image(sim.position_at(s.i, s.time), v_[s.i], sim.position_at(s.j, s.time), v_[s.j], L,
                                       shear_rate, s.time);
            out.delta_v_i = sim.velocity(s.i) - v_[s.i];
            v_[s.i] = sim.velocity(s.i);
            v_[s.j] = sim.velocity(s.j);
            return true;
        }
        if (s.i >= 0) v_[s.i] = sim.velocity(s.i);
        if (s.j >= 0) v_[s.j] = sim.velocity(s.j);
        return false;
    }

private:
    std::vector<edmd::Vec3> v_;
};

}  // namespace test
