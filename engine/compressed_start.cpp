#include "compressed_start.hpp"

#include <gsl/gsl_rng.h>

#include <cmath>
#include <limits>
#include <memory>
#include <queue>
#include <string>
#include <tuple>

#include "initial_state.hpp"
#include "simulation.hpp"

namespace edmd {

namespace {

constexpr double never = std::numeric_limits<double>::infinity();

// Spheres of diameter σ(t) = σ0 + a t in a periodic cube, every sphere moving freely between
// collisions and keeping its own clock (positions at time `time[i]`).
class Growth {
public:
    Growth(std::vector<Vec3> positions, std::vector<Vec3> velocities, double box, double sigma0, double rate)
        : r_(std::move(positions)), v_(std::move(velocities)), time_(r_.size(), 0.0), count_(r_.size(), 0),
          partner_(r_.size(), -1), partner_count_(r_.size(), 0), box_(box), sigma0_(sigma0), rate_(rate) {}

    int size() const { return static_cast<int>(r_.size()); }
    double diameter(double t) const { return sigma0_ + rate_ * t; }

    // Earliest contact of i with any other sphere after `now` (all O(N) partners).
    void predict(int i) {
        advance(i);
        double best = never;
        int best_j = -1;
        for (int j = 0; j < size(); ++j) {
            if (j == i) continue;
            const double t = contact_time(i, j);
            if (t < best) {
                best = t;
                best_j = j;
            }
        }
        partner_[i] = best_j;
        partner_count_[i] = best_j >= 0 ? count_[best_j] : 0;
        if (best_j >= 0) queue_.push({now_ + best, i, count_[i]});
    }

    // Runs events until the diameter reaches `sigma_end`; rescales the velocities to `temperature`
    // every N collisions (growth feeds energy in). Returns the number of collisions.
    std::int64_t grow_to(double sigma_end, double temperature, std::int64_t max_collisions) {
        const double t_end = (sigma_end - sigma0_) / rate_;
        std::int64_t collisions = 0;
        for (int i = 0; i < size(); ++i) predict(i);
        while (true) {
            if (queue_.empty()) throw SimulationError("compressed start: no sphere has a collision left");
            const auto [t, i, stamp] = queue_.top();
            if (t >= t_end) break;
            queue_.pop();
            if (stamp != count_[i]) continue;  // i collided since: this event is gone
            now_ = t;
            const int j = partner_[i];
            if (count_[j] != partner_count_[i]) {  // the partner collided first: look again
                predict(i);
                continue;
            }
            collide(i, j);
            if (++collisions % size() == 0) rescale(temperature);
            if (collisions > max_collisions)
                throw SimulationError("compressed start: the packing jammed at phi = " +
                                      std::to_string(packing_fraction(diameter(now_))) +
                                      " (growth stalls near random close packing): lower [system] growth_rate or "
                                      "packing_fraction");
        }
        now_ = t_end;
        for (int i = 0; i < size(); ++i) advance(i);
        return collisions;
    }

    std::vector<Vec3> positions() const {
        std::vector<Vec3> out = r_;
        for (Vec3& p : out)
            for (int a = 0; a < 3; ++a) p[a] -= box_ * std::floor(p[a] / box_);
        return out;
    }
    const std::vector<Vec3>& velocities() const { return v_; }

private:
    void advance(int i) {
        r_[i] += (now_ - time_[i]) * v_[i];
        time_[i] = now_;
    }

    Vec3 separation(int i, int j) const {  // r_i − r_j at now_, nearest image
        Vec3 dr = (r_[i] + (now_ - time_[i]) * v_[i]) - (r_[j] + (now_ - time_[j]) * v_[j]);
        for (int a = 0; a < 3; ++a) dr[a] -= box_ * std::nearbyint(dr[a] / box_);
        return dr;
    }

    // Time from now_ to contact: |dr + dv s|² = (σ + a s)², i.e. A s² + 2 B s + C = 0 with
    // A = dv² − a², B = dr·dv − σ a, C = dr² − σ². B < 0: approaching faster than the contact
    // distance grows, the smaller root (in the form that keeps its digits). B ≥ 0: only a pair
    // whose relative speed is below a (A < 0) is caught up by the growth.
    double contact_time(int i, int j) const {
        const Vec3 dr = separation(i, j), dv = v_[i] - v_[j];
        const double sigma = diameter(now_);
        const double a = dv.x * dv.x + dv.y * dv.y + dv.z * dv.z - rate_ * rate_;
        const double b = dot(dr, dv) - sigma * rate_;
        const double c = std::max(0.0, dot(dr, dr) - sigma * sigma);
        const double discriminant = b * b - a * c;
        if (discriminant < 0.0) return never;
        if (b < 0.0) return c / (-b + std::sqrt(discriminant));
        return a < 0.0 ? (b + std::sqrt(discriminant)) / -a : never;
    }

    // Lubachevsky–Stillinger collision: elastic in the frame of the growing contact, so the pair
    // leaves with normal speed u' = 2a − u > a and separates faster than the spheres grow.
    void collide(int i, int j) {
        advance(i);
        advance(j);
        const Vec3 dr = separation(i, j);
        const Vec3 n = (1.0 / norm(dr)) * dr;
        const double u = dot(v_[i] - v_[j], n);
        const double change = 2.0 * (rate_ - u);
        v_[i] += (0.5 * change) * n;
        v_[j] -= (0.5 * change) * n;
        ++count_[i];
        ++count_[j];
        predict(i);
        predict(j);
    }

    void rescale(double temperature) {
        double sum2 = 0.0;
        for (const Vec3& v : v_) sum2 += dot(v, v);
        const double scale = std::sqrt(temperature * 3.0 * (size() - 1) / sum2);
        for (int i = 0; i < size(); ++i) {
            advance(i);
            v_[i] = scale * v_[i];
            ++count_[i];  // every pending event is now stale
        }
        queue_ = {};
        for (int i = 0; i < size(); ++i) predict(i);
    }

    double packing_fraction(double sigma) const {
        return size() * M_PI * sigma * sigma * sigma / (6.0 * box_ * box_ * box_);
    }

    // (time, sphere, the sphere's collision count when scheduled): earliest first, ties by index.
    using Entry = std::tuple<double, int, std::uint32_t>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue_;
    std::vector<Vec3> r_, v_;
    std::vector<double> time_;
    std::vector<std::uint32_t> count_;
    std::vector<int> partner_;
    std::vector<std::uint32_t> partner_count_;
    double box_, sigma0_, rate_, now_ = 0.0;
};

// Random sequential addition: uniform trial positions, rejected when closer than σ to a placed one.
std::vector<Vec3> random_positions(int n, double box, double sigma, gsl_rng* rng) {
    std::vector<Vec3> out;
    out.reserve(static_cast<std::size_t>(n));
    for (std::int64_t trials = 0; static_cast<int>(out.size()) < n; ++trials) {
        if (trials > 1000LL * n) throw SimulationError("compressed start: random placement failed");
        const Vec3 p{box * gsl_rng_uniform(rng), box * gsl_rng_uniform(rng), box * gsl_rng_uniform(rng)};
        bool free = true;
        for (const Vec3& q : out) {
            Vec3 d = p - q;
            for (int a = 0; a < 3; ++a) d[a] -= box * std::nearbyint(d[a] / box);
            if (dot(d, d) < sigma * sigma) {
                free = false;
                break;
            }
        }
        if (free) out.push_back(p);
    }
    return out;
}

}  // namespace

CompressedState compressed_start(int particles, const Compression& c) {
    const double L = c.box_length;
    const double phi = particles * M_PI / (6.0 * L * L * L);
    CompressedState out;
    out.start_packing_fraction = std::min(phi, 0.25);
    const double sigma0 = std::cbrt(out.start_packing_fraction / phi);
    // Positions from their own stream (the seed's bits scrambled), so they are not correlated with
    // the velocities, which come from the seed itself exactly as for the FCC start.
    const std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)> rng(gsl_rng_alloc(gsl_rng_mt19937), gsl_rng_free);
    gsl_rng_set(rng.get(), c.seed ^ 0x5bd1e995UL);
    std::vector<Vec3> positions = random_positions(particles, L, sigma0, rng.get());
    std::vector<Vec3> velocities = initial_velocities(positions, L, 0.0, c.temperature, c.seed);
    Growth growth(std::move(positions), std::move(velocities), L, sigma0, c.growth_rate);
    // 10^4 collisions per sphere: far more than growth to phi = 0.6 takes at the default rate.
    out.collisions = growth.grow_to(1.0 + 1e-9, c.temperature, 10000LL * particles);
    out.positions = growth.positions();
    out.velocities = growth.velocities();
    return out;
}

}  // namespace edmd
