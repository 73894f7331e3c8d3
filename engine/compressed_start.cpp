#include "compressed_start.hpp"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "calendar.hpp"
#include "growth_cells.hpp"
#include "nearest_image.hpp"
#include "simulation.hpp"
#include "hard_spheres.hpp"

namespace edmd {

namespace {

using growth::CellGrid;
using growth::places_in_cell_order;
using growth::sorted_by_cell;

constexpr double never = std::numeric_limits<double>::infinity();

// The growth runs at rest: the nearest image in the unsheared cube (common/nearest_image.hpp).
Vec3 nearest_image(Vec3 d, double box) {
    const common::Separation s = common::nearest_image(d.x, d.y, d.z, {box, 0.0});
    return {s.x, s.y, s.z};
}

// Random sequential addition: uniform trial positions, rejected when closer than σ to a placed
// one. The trials are drawn in batches of N/8 and tried in the order of their cells, so that a
// trial finds its neighbours' records in cache (drawn in random order, 10^6 spheres took a minute
// waiting on memory). Far below the jamming of sequential addition (φ ≈ 0.38) the order leaves no
// mark that the growth does not erase.
std::vector<Vec3> random_positions(int n, double box, double sigma, gsl_rng* rng) {
    CellGrid grid(box, sigma, n);
    std::vector<Vec3> out;
    out.reserve(static_cast<std::size_t>(n));
    const int batch = std::max(1, n / 8);
    std::int64_t trials = 0;
    while (static_cast<int>(out.size()) < n) {
        std::vector<Vec3> tries(static_cast<std::size_t>(batch));
        for (Vec3& p : tries) p = {box * gsl_rng_uniform(rng), box * gsl_rng_uniform(rng), box * gsl_rng_uniform(rng)};
        for (const Vec3& p : sorted_by_cell(tries, grid)) {
            if (static_cast<int>(out.size()) == n) break;
            if (++trials > 1000LL * n) throw SimulationError("compressed start: random placement failed");
            const int cell = grid.cell_of(p);
            bool free = true;
            grid.for_each_near(cell, [&](int j, const Vec3&) {
                const Vec3 d = nearest_image(p - out[j], box);
                if (dot(d, d) < sigma * sigma) free = false;
            });
            if (!free) continue;
            grid.insert(static_cast<int>(out.size()), cell);
            out.push_back(p);
        }
    }
    return out;
}

// Spheres of diameter σ(t) = σ0 + a t in a periodic cube, every sphere moving freely between
// events and keeping its own clock (position r at its own time). Each sphere has one event in the
// calendar: its earliest known collision, or its crossing into the next cell if that comes first.
//
// A sphere's plan keeps the two earliest collisions its scans found, c1 ≤ c2, each with the
// partner's collision count at the time; every other partner of the scanned cells that has not
// collided since collides later than c2 (if at all). A partner that has collided since was
// predicted anew itself, and that scan saw this sphere: its collision is found from the other
// side. So:
// - when c1 comes due but its partner has collided since (stale), c2 takes its place if its
//   partner has not; only then is a new scan needed;
// - when the sphere crosses into the next cell, c1 and c2 (if still good) stay and only the layer
//   of 9 cells that has come into reach is scanned (Smallenburg's EDMD codes do the same).
class Growth {
public:
    Growth(const std::vector<Vec3>& positions, const std::vector<Vec3>& velocities, double box, double sigma0,
           double rate)
        : grid_(box, sigma0, static_cast<int>(positions.size())), spheres_(positions.size()),
          plans_(positions.size()), box_(box), sigma_base_(sigma0), rate_(rate) {
        identity_.resize(positions.size());
        for (int i = 0; i < size(); ++i) {
            spheres_[i].r = positions[i];
            spheres_[i].v = velocities[i];
            grid_.insert(i, spheres_[i].cell = grid_.cell_of(positions[i]));
            identity_[i] = i;
        }
        calendar_.reset(size(), 1.0, 0.0);
    }

    int size() const { return static_cast<int>(spheres_.size()); }
    double diameter(double t) const { return sigma_base_ + rate_ * (t - time_base_); }
    // From now on the diameters grow at `rate` (the next grow_to predicts every sphere anew).
    void change_rate(double rate) {
        sigma_base_ = diameter(now_);
        time_base_ = now_;
        rate_ = rate;
    }
    std::int64_t events() const { return events_; }

    // Runs events until the diameter reaches `sigma_end`. Growth feeds energy in (each collision
    // adds a (a − u) to the pair's kinetic energy), which slows the growth relative to the thermal
    // motion; the velocities are rescaled to `temperature` whenever the kinetic energy has risen
    // 25 % above it, about every 4 N collisions at a = 0.05 (so the growth rate relative to the
    // thermal speed varies by 11 %). Rescaling makes every prediction stale and costs N
    // predictions; at 10 % it came every 1.6 N collisions and took a fifth of the growth's time.
    // Returns the number of collisions.
    std::int64_t grow_to(double sigma_end, double temperature, std::int64_t max_collisions,
                         const std::function<void(double)>& progress) {
        const double t_end = time_base_ + (sigma_end - sigma_base_) / rate_;
        const double target_energy = 1.5 * (size() - 1) * temperature;
        kinetic_energy_ = 0.0;
        for (const Sphere& s : spheres_) kinetic_energy_ += 0.5 * dot(s.v, s.v);
        std::int64_t collisions = 0;
        predict_all();
        while (true) {
            const int i = calendar_.top();
            if (i < 0) throw SimulationError("compressed start: no sphere has an event left");
            if (const int next = calendar_.likely_next(); next >= 0) read_ahead(next);
            if (plans_[i].first.partner >= 0) read_ahead(plans_[i].first.partner);  // predicted after i
            const double t = calendar_.time_of(i);
            if (t >= t_end) break;
            now_ = t;
            if (++events_ % (1 << 16) == 0 && progress) progress(packing_fraction(diameter(now_)));
            Plan& plan = plans_[i];
            if (!plan.collision_first()) {
                cross(i);
            } else if (!good(plan.first)) {  // the partner collided first
                if (good(plan.second)) {
                    plan.first = plan.second;
                    // Later collisions are not known, unless there are none.
                    if (plan.second.partner != none) plan.second = Candidate{plan.second.time, unknown, 0};
                    schedule(i);
                } else {
                    predict(i);
                }
            } else {
                collide(i, plan.first.partner);
                ++collisions;
                if (kinetic_energy_ > 1.25 * target_energy) rescale(target_energy);
                if (collisions > max_collisions)
                    throw SimulationError("compressed start: the packing jammed at phi = " +
                                          std::to_string(packing_fraction(diameter(now_))) +
                                          " (growth stalls near random close packing): lower [system] growth_rate "
                                          "or packing_fraction");
            }
        }
        now_ = t_end;
        for (int i = 0; i < size(); ++i) advance(i);
        return collisions;
    }

    // Positions at the end, in [0, L)³ (a sphere may sit a round-off outside its cell), in the
    // order the spheres were given.
    std::vector<Vec3> positions() const {
        std::vector<Vec3> out(spheres_.size());
        for (int i = 0; i < size(); ++i) {
            Vec3 p = spheres_[i].r;
            for (int a = 0; a < 3; ++a) {
                p[a] -= box_ * std::floor(p[a] / box_);
                if (p[a] >= box_) p[a] = 0.0;  // −tiny wraps to L in round-off
            }
            out[identity_[i]] = p;
        }
        return out;
    }

private:
    static constexpr int none = -1;     // no partner: no collision was found
    static constexpr int unknown = -2;  // no partner known, but one may come after `time`

    // What an event reads of a sphere, in one 64-byte record.
    struct alignas(64) Sphere {
        Vec3 r;  // at `time`
        double time = 0.0;
        Vec3 v;
        std::uint32_t collisions = 0;  // bumped at each collision and rescaling: marks predictions stale
        std::int32_t cell = 0;
    };
    static_assert(sizeof(Sphere) == 64);

    struct Candidate {
        double time = never;  // absolute
        int partner = none;
        std::uint32_t partner_collisions = 0;
    };
    // A sphere's plan: its two earliest known collisions and its next cell crossing.
    struct Plan {
        Candidate first, second;
        double crossing_time = never;
        int crossing_face = -1;
        bool collision_first() const { return first.partner >= 0 && first.time < crossing_time; }
        void offer(double time, int partner, std::uint32_t count) {
            if (time >= second.time) return;
            if (time < first.time) {
                second = first;
                first = {time, partner, count};
            } else {
                second = {time, partner, count};
            }
        }
    };

    // A candidate whose partner has not collided since, or none at all (nothing else is known to
    // come before the crossing).
    bool good(const Candidate& c) const {
        return c.partner == none || (c.partner >= 0 && spheres_[c.partner].collisions == c.partner_collisions);
    }

    void advance(int i) {
        Sphere& s = spheres_[i];
        s.r += (now_ - s.time) * s.v;
        s.time = now_;
    }

    // Time from now_ to contact of i (advanced to now_) with j at separation dr = r_i − r_j:
    // |dr + dv s|² = (σ + a s)², i.e. A s² + 2 B s + C = 0 with A = dv² − a², B = dr·dv − σ a,
    // C = dr² − σ². B < 0: approaching faster than the contact distance grows, the smaller root (in
    // the form that keeps its digits). B ≥ 0: only a pair whose relative speed is below a (A < 0)
    // is caught up by the growth.
    double contact_time(const Vec3& dr, const Vec3& dv, double sigma) const {
        const double b = dot(dr, dv) - sigma * rate_;
        const double a = dot(dv, dv) - rate_ * rate_;
        if (b >= 0.0 && a >= 0.0) return never;  // receding faster than the spheres grow: most pairs
        const double c = std::max(0.0, dot(dr, dr) - sigma * sigma);
        const double discriminant = b * b - a * c;
        if (discriminant < 0.0) return never;
        if (b < 0.0) return c / (-b + std::sqrt(discriminant));
        return (b + std::sqrt(discriminant)) / -a;
    }

    // When i (advanced to now_) leaves its cell, and through which face (2 axis + 1 when
    // upwards). One cell per side has no faces to cross.
    void plan_crossing(int i) {
        const Sphere& s = spheres_[i];
        Plan& plan = plans_[i];
        plan.crossing_time = never;
        plan.crossing_face = -1;
        if (grid_.per_side() == 1) return;
        const auto c = grid_.coordinates_of(s.cell);
        const double w = grid_.width();
        for (int a = 0; a < 3; ++a) {
            if (s.v[a] == 0.0) continue;
            const bool up = s.v[a] > 0.0;
            const double wall = (c[a] + (up ? 1 : 0)) * w;
            const double t = now_ + std::max(0.0, (wall - s.r[a]) / s.v[a]);
            if (t < plan.crossing_time) {
                plan.crossing_time = t;
                plan.crossing_face = 2 * a + (up ? 1 : 0);
            }
        }
    }

    // Offers i's plan the collisions with the spheres `scan` visits.
    template <typename Scan>
    void offer_collisions(int i, const Scan& scan) {
        const Sphere& s = spheres_[i];
        Plan& plan = plans_[i];
        const double sigma = diameter(now_);
        scan([&](int j, const Vec3& shift) {
            if (j == i) return;
            const Sphere& o = spheres_[j];
            const Vec3 rj = o.r + (now_ - o.time) * o.v;
            // The cell's image shift, or (fewer than 3 cells per side) the nearest image.
            const Vec3 dr = std::isnan(shift.x) ? nearest_image(s.r - rj, box_) : s.r - (rj + shift);
            const double t = contact_time(dr, s.v - o.v, sigma);
            if (t < never) plan.offer(now_ + t, j, o.collisions);
        });
    }

    // Asks the memory for what the event of sphere k (likely the next one) will read: its records
    // and its cells. Beyond the cache an event otherwise waits on memory a dozen times in a row.
    void read_ahead(int k) const {
        __builtin_prefetch(&spheres_[k]);
        __builtin_prefetch(&plans_[k]);
        grid_.prefetch_near(spheres_[k].cell);
    }

    void schedule(int i) {
        const Plan& plan = plans_[i];
        calendar_.schedule(i, plan.collision_first() ? plan.first.time : plan.crossing_time);
    }

    // A new plan from the 27 cells around i.
    void predict(int i) {
        advance(i);
        plans_[i].first = plans_[i].second = Candidate{};
        plan_crossing(i);
        offer_collisions(i, [&](auto&& visit) { grid_.for_each_near(spheres_[i].cell, visit); });
        schedule(i);
    }

    void predict_all() {
        for (int i = 0; i < size(); ++i) predict(i);
        // The bucket width of the engine's calendar: a few events per bucket (simulation.cpp).
        double ahead = 0.0;
        int finite = 0;
        for (int i = 0; i < size(); ++i)
            if (std::isfinite(calendar_.time_of(i))) {
                ahead += calendar_.time_of(i) - now_;
                ++finite;
            }
        if (finite > 0 && ahead > 0.0) calendar_.retune(4.0 * ahead / (static_cast<double>(finite) * finite), now_);
    }

    // i moves into the next cell through its crossing face; across the box's faces its position
    // wraps by L. Nobody else's plan changes: i's velocity and (up to the image) its position are
    // the same. i keeps its collisions if they are still good and scans the new layer only.
    void cross(int i) {
        advance(i);
        Sphere& s = spheres_[i];
        Plan& plan = plans_[i];
        auto c = grid_.coordinates_of(s.cell);
        const int face = plan.crossing_face, axis = face / 2, n = grid_.per_side();
        const bool up = face % 2 == 1;
        c[axis] += up ? 1 : -1;
        if (c[axis] == n) {
            c[axis] = 0;
            s.r[axis] -= box_;
        } else if (c[axis] < 0) {
            c[axis] = n - 1;
            s.r[axis] += box_;
        }
        grid_.remove(i, s.cell);
        grid_.insert(i, s.cell = grid_.cell_at(c));
        if (n < 4 || !good(plan.first) || !good(plan.second)) {
            predict(i);
            return;
        }
        plan_crossing(i);
        offer_collisions(i, [&](auto&& visit) { grid_.for_each_in_new_layer(s.cell, axis, up, visit); });
        schedule(i);
    }

    // Lubachevsky–Stillinger collision: elastic in the frame of the growing contact, so the pair
    // leaves with normal speed u' = 2a − u > a and separates faster than the spheres grow.
    void collide(int i, int j) {
        advance(i);
        advance(j);
        Sphere &si = spheres_[i], &sj = spheres_[j];
        const Vec3 dr = nearest_image(si.r - sj.r, box_);
        const Vec3 n = (1.0 / norm(dr)) * dr;
        const double u = dot(si.v - sj.v, n);
        const double change = 2.0 * (rate_ - u);
        kinetic_energy_ += rate_ * (rate_ - u);  // ¼ (u′² − u²) with u′ = 2a − u
        si.v += (0.5 * change) * n;
        sj.v -= (0.5 * change) * n;
        ++si.collisions;
        ++sj.collisions;
        predict(i);
        predict(j);
    }

    void rescale(double target_energy) {
        double sum2 = 0.0;
        for (const Sphere& s : spheres_) sum2 += dot(s.v, s.v);
        const double scale = std::sqrt(2.0 * target_energy / sum2);
        kinetic_energy_ = target_energy;
        for (int i = 0; i < size(); ++i) {
            advance(i);
            spheres_[i].v = scale * spheres_[i].v;
        }
        renumber_by_cell();
        predict_all();  // every prediction is stale: new velocities, new numbers
    }

    // Spheres drift from the cells they were numbered by (several diameters over a growth), and
    // the records of neighbouring cells then lie all over memory. Numbering them by cell again
    // (cells in index order, a cell's spheres in their old order) keeps neighbours near in memory;
    // done when every prediction is renewed anyway.
    void renumber_by_cell() {
        std::vector<int> cell(spheres_.size());
        for (int i = 0; i < size(); ++i) cell[i] = spheres_[i].cell;
        const std::vector<std::size_t> place = places_in_cell_order(cell, grid_);
        std::vector<Sphere> spheres(spheres_.size());
        std::vector<int> identity(spheres_.size());
        for (int i = 0; i < size(); ++i) {
            const std::size_t k = place[i];
            spheres[k] = spheres_[i];
            spheres[k].collisions = 0;
            identity[k] = identity_[i];
        }
        spheres_ = std::move(spheres);
        identity_ = std::move(identity);
        grid_.clear();
        for (int i = 0; i < size(); ++i) grid_.insert(i, spheres_[i].cell);
    }

    double packing_fraction(double sigma) const {
        return size() * M_PI * sigma * sigma * sigma / (6.0 * box_ * box_ * box_);
    }

    CellGrid grid_;
    std::vector<Sphere> spheres_;
    std::vector<Plan> plans_;
    std::vector<int> identity_;  // the index each sphere was given
    EventCalendar calendar_;
    double box_;
    double sigma_base_, time_base_ = 0.0, rate_;  // σ(t) = sigma_base_ + rate_ (t − time_base_)
    double now_ = 0.0;
    double kinetic_energy_ = 0.0;  // ½ Σ |v|², kept up to date collision by collision
    std::int64_t events_ = 0;
};

// Below this packing fraction the spheres grow fast_growth_factor times as fast as growth_rate
// asks: the fluid there relaxes within a few collisions per sphere, so growing it slowly buys no
// better packing, while it took half the growth's time at N = 10^6, φ = 0.5.
constexpr double fast_growth_below = 0.40;
constexpr double fast_growth_factor = 4.0;

// The growth's own velocities: Gaussian from a stream of their own, Σ v = 0, Σ |v|² = 3 (N − 1) T.
std::vector<Vec3> growth_velocities(int n, double temperature, unsigned long seed) {
    const std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)> rng(gsl_rng_alloc(gsl_rng_mt19937), gsl_rng_free);
    gsl_rng_set(rng.get(), seed);
    std::vector<Vec3> v(static_cast<std::size_t>(n));
    Vec3 mean;
    for (Vec3& vi : v) {
        vi = {gsl_ran_gaussian(rng.get(), 1.0), gsl_ran_gaussian(rng.get(), 1.0), gsl_ran_gaussian(rng.get(), 1.0)};
        mean += vi;
    }
    mean = (1.0 / n) * mean;
    double sum2 = 0.0;
    for (Vec3& vi : v) {
        vi -= mean;
        sum2 += dot(vi, vi);
    }
    const double scale = std::sqrt(temperature * 3.0 * (n - 1) / sum2);
    for (Vec3& vi : v) vi = scale * vi;
    return v;
}

}  // namespace

GrowthResult grow_spheres(const std::vector<Vec3>& positions, const std::vector<Vec3>& velocities, double box_length,
                          double sigma0, double growth_rate, double sigma_end, double temperature,
                          std::int64_t max_collisions, const std::function<void(double)>& progress) {
    Growth growth(positions, velocities, box_length, sigma0, growth_rate);
    GrowthResult out;
    out.collisions = growth.grow_to(sigma_end, temperature, max_collisions, progress);
    out.events = growth.events();
    out.positions = growth.positions();
    return out;
}

CompressedStart compressed_start(int particles, const Compression& c) {
    const double L = c.box_length;
    const double phi = common::packing_fraction(particles, L);
    CompressedStart out;
    out.start_packing_fraction = std::min(phi, 0.25);
    const double sigma0 = std::cbrt(out.start_packing_fraction / phi);
    // Positions and the growth's velocities from streams of their own (the seed's bits scrambled),
    // so that neither is correlated with the run's velocities, which come from the seed itself.
    const std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)> rng(gsl_rng_alloc(gsl_rng_mt19937), gsl_rng_free);
    gsl_rng_set(rng.get(), c.seed ^ 0x5bd1e995UL);
    const std::vector<Vec3> positions =
        sorted_by_cell(random_positions(particles, L, sigma0, rng.get()), CellGrid(L, sigma0, particles));
    Growth growth(positions, growth_velocities(particles, c.temperature, c.seed ^ 0x9e3779b9UL), L, sigma0,
                  fast_growth_factor * c.growth_rate);
    // 10^4 collisions per sphere: far more than growth to phi = 0.6 takes at the default rate.
    const std::int64_t most = 10000LL * particles;
    const double sigma_end = 1.0 + 1e-9;
    const double sigma_fast = std::min(sigma_end, std::cbrt(fast_growth_below / phi));
    out.collisions = growth.grow_to(sigma_fast, c.temperature, most, c.progress);
    if (sigma_fast < sigma_end) {
        growth.change_rate(c.growth_rate);
        out.collisions += growth.grow_to(sigma_end, c.temperature, most - out.collisions, c.progress);
    }
    out.events = growth.events();
    out.positions = sorted_by_cell(growth.positions(), CellGrid(L, sigma0, particles));
    return out;
}

}  // namespace edmd
