// What the Simulation's translation units share (simulation.cpp is the hot path; the set-up and
// layout, the neighbour lists, the sheared boundary's shift, the observables and the checkpoint
// transfer have files of their own): constants of the dynamics, small helpers, and the members
// that every one of them inlines (a sphere's position, its flight integrals). Not part of the
// engine's interface: only engine/simulation*.cpp, neighbour_lists.cpp, sheared_boundary.cpp and
// channel.cpp include it.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <string>

#include "simulation.hpp"

namespace edmd {
namespace simulation_internal {

// The event code of a shell exit (cell crossings use the faces 0..5).
constexpr int shell_exit_face = 6;

// Inelastic collapse (McNamara & Young 1994): the collision intervals of a few spheres shrink
// geometrically, so double precision runs out after a few dozen collisions and time stops advancing.
// Ten collisions in a row of one sphere, each within 1e-9 τ of the last, are taken as its signature:
// in an elastic fluid the chance of even two in a row is ~(ω · 1e-9)² per collision.
constexpr double collapse_interval = 1e-9;
constexpr int collapse_count = 10;
// Overlaps below this are round-off at contact and are not counted (the largest is still kept).
constexpr double overlap_noise = 1e-12;
// Mean number of events per calendar bucket (a speed knob only: results do not depend on it).
constexpr double events_per_bucket = 4.0;

inline int floor_div(int a, int n) { return a >= 0 ? a / n : -((-a + n - 1) / n); }

// Gives every block of `blocks` (fixed-capacity arrays, counts[k] entries used in block k) four
// more slots, in place: blocks move up from the last to the first, so none is overwritten before
// it has moved and no second copy is made. The new slots hold `fill`. Returns the new capacity.
inline int widen_blocks(LargeArray<std::int32_t>& blocks, const LargeArray<std::int32_t>& counts, int capacity,
                 std::int32_t fill) {
    const std::size_t from = static_cast<std::size_t>(capacity), to = from + 4;
    blocks.resize(counts.size() * to, fill);
    for (std::size_t k = counts.size(); k-- > 0;) {
        std::memmove(&blocks[k * to], &blocks[k * from], static_cast<std::size_t>(counts[k]) * sizeof(std::int32_t));
        std::fill(blocks.begin() + static_cast<std::ptrdiff_t>(k * to + counts[k]),
                  blocks.begin() + static_cast<std::ptrdiff_t>((k + 1) * to), fill);
    }
    return static_cast<int>(to);
}



inline std::string describe_time(double t) {
    std::ostringstream os;
    os.precision(10);
    os << t;
    return os.str();
}


}  // namespace simulation_internal

inline Vec3 Simulation::position_of(int i, double t) const {
    const Particle& p = particles_[i];
    return p.position + (t - p.time) * p.velocity;
}

// Along a flight Δu_x = a + b s (s = time since t0): a = v_x − γ̇ (y(t0) − L/2), b = −γ̇ v_y.
inline std::pair<double, double> Simulation::fluctuating_x_line(const Particle& p, double t0) const {
    const double y0 = p.position.y + (t0 - p.time) * p.velocity.y;
    return {p.velocity.x - boundary_.shear_rate * (y0 - half_box_), -boundary_.shear_rate * p.velocity.y};
}

inline double Simulation::add_kinetic_integral(const Particle& p, double t0, double t1, std::array<double, 6>& sum) const {
    // Δu_x = a + b s, Δu_y = v_y, Δu_z = v_z: exact integrals of their products over the flight.
    const double dt = t1 - t0;
    if (dt <= 0.0) return 0.0;
    const auto [a, b] = fluctuating_x_line(p, t0);
    const double ux_integral = a * dt + 0.5 * b * dt * dt;
    sum[0] += a * a * dt + a * b * dt * dt + b * b * dt * dt * dt / 3.0;
    sum[1] += p.velocity.y * p.velocity.y * dt;
    sum[2] += p.velocity.z * p.velocity.z * dt;
    sum[3] += p.velocity.y * ux_integral;
    sum[4] += p.velocity.z * ux_integral;
    sum[5] += p.velocity.y * p.velocity.z * dt;
    return ux_integral;
}

// ∫ Δu_x dt over a flight from t0 to t1: the affine-free displacement in x (docs/design.md).
inline double Simulation::fluctuating_x_integral(const Particle& p, double t0, double t1) const {
    const double dt = t1 - t0;
    if (dt <= 0.0) return 0.0;
    const auto [a, b] = fluctuating_x_line(p, t0);
    return a * dt + 0.5 * b * dt * dt;
}

}  // namespace edmd
