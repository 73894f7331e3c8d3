// What the Simulation shows of its state at a time t (positions, the fluctuating velocity, the
// affine-free position, the correlator's samples, energy and momentum) and
// the sums averaged over a phase. Sums over spheres run in id order, so the internal numbering
// never changes a result.
#include "kernels.hpp"
#include "simulation_internal.hpp"

namespace edmd {

using namespace simulation_internal;

void Simulation::wrapped_position_at(int id, double t, Vec3& r, std::array<std::int32_t, 3>& image) const {
    r = position_at(id, t);
    image = images_[index_of_[id]];
    if (!lists_) return;  // cell lists keep positions in the box (up to round-off) by their crossings
    const double L = boundary_.box_length;
    for (int axis = 0; axis < 3; ++axis) {
        double wraps = std::floor(r[axis] / L);
        r[axis] -= wraps * L;
        if (r[axis] >= L) {  // a tiny negative coordinate plus L can round to L itself
            r[axis] -= L;
            wraps += 1.0;
        }
        image[axis] += static_cast<std::int32_t>(wraps);
    }
}

double Simulation::next_event_time() {
    const int i = calendar_.top();
    const double t = i >= 0 ? calendar_.time_of(i) : never;
    return time_origin_ + std::min(t, boundary_.next_epoch_time());
}

// The public interface speaks the run's time t; inside, clocks count from time_origin_.
Vec3 Simulation::position_at(int id, double t) const { return position_of(index_of_[id], t - time_origin_); }

Vec3 Simulation::affine_free_position_at(int id, double t) const {
    const int i = index_of_[id];
    const Particle& p = particles_[i];
    const double local = t - time_origin_;
    const Vec3 r = position_of(i, local);
    const double L = boundary_.box_length;
    return {affine_free_x_[i] + fluctuating_x_integral(p, p.time, local), r.y + images_[i][1] * L,
            r.z + images_[i][2] * L};
}

void Simulation::observe_at(double t, const Vec3* reference, float* const velocity[3],
                            float* const displacement[3]) const {
    const double local = t - time_origin_;
    const double L = boundary_.box_length;
    // In id order, so that the six columns and the reference are written and read in sequence;
    // the spheres' records, scattered by the renumbering, are asked for `ahead` ids early. In
    // memory order the columns took scattered writes instead, six lines a sphere against three
    // reads here: at N = 32000, φ = 0.5 elastic with the paper's sampling, this pass went from 7.6
    // to 5.3 % of the run's samples (perf) and the run from 7.7 to 6.6 s, with the same bits.
    constexpr int ahead = 16;
    const int n = size();
    for (int id = 0; id < n; ++id) {
        if (id + ahead < n) {
            const int later = index_of_[id + ahead];
            __builtin_prefetch(&particles_[later]);
            __builtin_prefetch(&images_[later]);
            __builtin_prefetch(&affine_free_x_[later]);
        }
        const int i = index_of_[id];
        const Particle& p = particles_[i];
        const Vec3 r = position_of(i, local);
        const Vec3 d = {affine_free_x_[i] + fluctuating_x_integral(p, p.time, local), r.y + images_[i][1] * L,
                        r.z + images_[i][2] * L};
        Vec3 u = p.velocity;
        u.x -= boundary_.shear_rate * (r.y - half_box_);
        for (int a = 0; a < 3; ++a) {
            velocity[a][id] = static_cast<float>(u[a]);
            displacement[a][id] = static_cast<float>(d[a] - reference[id][a]);
        }
    }
}

Vec3 Simulation::fluctuating_velocity_at(int id, double t) const {
    Vec3 u = velocity(id);
    u.x -= boundary_.shear_rate * (position_at(id, t).y - half_box_);
    return u;
}

// Sums over particles run in id order, so that the internal numbering never changes a result.
double Simulation::kinetic_energy_at(double t) const {
    double sum = 0.0;
    for (int id = 0; id < size(); ++id) {
        const Vec3 u = fluctuating_velocity_at(id, t);
        sum += dot(u, u);
    }
    return 0.5 * sum;
}

Vec3 Simulation::momentum() const {
    Vec3 sum;
    for (int id = 0; id < size(); ++id) sum += velocity(id);
    return sum;
}

Vec3 Simulation::fluctuating_momentum_at(double t) const {
    Vec3 sum;
    for (int id = 0; id < size(); ++id) sum += fluctuating_velocity_at(id, t);
    return sum;
}

void Simulation::begin_averaging() {
    sums_ = Accumulators{};
    sums_.start_time = time();
    sums_.start_collisions = counters_.collisions;
    // Flights in progress count from now on: pre-subtract the parts before now.
    std::array<double, 6> before{};
    for (int id = 0; id < size(); ++id) {
        const Particle& p = particles_[index_of_[id]];
        add_kinetic_integral(p, p.time, now_, before);
    }
    for (int c = 0; c < 6; ++c) sums_.kinetic[c] = -before[c];
}

Accumulators Simulation::averages_at(double t) const { return flights_counted_to(t - time_origin_); }

Accumulators Simulation::flights_counted_to(double local_time) const {
    Accumulators out = sums_;
    for (int id = 0; id < size(); ++id) {
        const Particle& p = particles_[index_of_[id]];
        add_kinetic_integral(p, p.time, local_time, out.kinetic);
    }
    return out;
}

}  // namespace edmd
