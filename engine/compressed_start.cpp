#include "compressed_start.hpp"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "calendar.hpp"
#include "simulation.hpp"

namespace edmd {

namespace {

constexpr double never = std::numeric_limits<double>::infinity();

// A periodic grid of n³ cubic cells of width w ≥ 1 d, each a fixed-capacity array of sphere
// indices. Two spheres closer than one diameter lie in the same or adjacent cells, so a sphere's
// partners are in the (up to) 27 cells around its own.
class CellGrid {
public:
    // `smallest_diameter` sets the capacity: no more spheres of that diameter fit in a cell than
    // Kepler's density π/√18 allows in the cube one diameter larger.
    CellGrid(double box, double smallest_diameter, int spheres) : box_(box) {
        n_ = std::max(1, static_cast<int>(std::floor(box / (1.0 + 1e-6))));
        width_ = box / n_;
        const double cube = width_ + smallest_diameter;
        capacity_ = static_cast<int>(std::floor(M_PI / std::sqrt(18.0) * cube * cube * cube /
                                                (M_PI / 6.0 * std::pow(smallest_diameter, 3)))) + 1;
        const std::size_t cells = static_cast<std::size_t>(n_) * n_ * n_;
        count_.assign(cells, 0);
        slots_.assign(cells * capacity_, -1);
        slot_of_.assign(static_cast<std::size_t>(spheres), -1);
        // Distinct neighbouring columns along one axis: with n < 3 the two sides are one cell.
        offsets_ = n_ == 1 ? std::vector<int>{0} : n_ == 2 ? std::vector<int>{-1, 0} : std::vector<int>{-1, 0, 1};
    }

    int per_side() const { return n_; }
    double width() const { return width_; }
    int cell_at(const std::array<int, 3>& c) const { return (c[2] * n_ + c[1]) * n_ + c[0]; }
    std::array<int, 3> coordinates_of(int cell) const { return {cell % n_, (cell / n_) % n_, cell / (n_ * n_)}; }
    int cell_of(const Vec3& r) const {
        std::array<int, 3> c{};
        for (int a = 0; a < 3; ++a) c[a] = std::clamp(static_cast<int>(std::floor(r[a] / width_)), 0, n_ - 1);
        return cell_at(c);
    }

    void insert(int sphere, int cell) {
        const int k = count_[cell]++;
        if (k >= capacity_) throw SimulationError("compressed start: a cell holds more spheres than fit without overlap");
        slots_[static_cast<std::size_t>(cell) * capacity_ + k] = sphere;
        slot_of_[sphere] = k;
    }
    void remove(int sphere, int cell) {  // the last sphere of the cell takes the freed slot
        int* slots = &slots_[static_cast<std::size_t>(cell) * capacity_];
        const int last = slots[--count_[cell]];
        slots[slot_of_[sphere]] = last;
        slot_of_[last] = slot_of_[sphere];
    }

    // Calls visit(j, shift) for every sphere j in the cells around `cell`, its own included, with
    // the shift (0 or ±L per axis) that takes j's position to the image next to `cell`. With fewer
    // than 3 cells per side a cell neighbours another on both sides, and no single shift is the
    // nearest image: there `shift` is nan and the caller takes the nearest image itself.
    template <typename Visit>
    void for_each_near(int cell, Visit&& visit) const {
        const auto c = coordinates_of(cell);
        const bool shifts = n_ >= 3;
        std::array<std::array<int, 3>, 3> index{};
        std::array<std::array<double, 3>, 3> shift{};
        for (int a = 0; a < 3; ++a)
            for (std::size_t k = 0; k < offsets_.size(); ++k) {
                const int raw = c[a] + offsets_[k];
                index[a][k] = (raw + n_) % n_;
                shift[a][k] = !shifts ? std::nan("") : raw < 0 ? -box_ : raw >= n_ ? box_ : 0.0;
            }
        const std::size_t m = offsets_.size();
        for (std::size_t kz = 0; kz < m; ++kz)
            for (std::size_t ky = 0; ky < m; ++ky)
                for (std::size_t kx = 0; kx < m; ++kx) {
                    const int near = (index[2][kz] * n_ + index[1][ky]) * n_ + index[0][kx];
                    const Vec3 image{shift[0][kx], shift[1][ky], shift[2][kz]};
                    const int* slots = &slots_[static_cast<std::size_t>(near) * capacity_];
                    for (int k = 0; k < count_[near]; ++k) visit(slots[k], image);
                }
    }

private:
    double box_, width_;
    int n_, capacity_;
    std::vector<int> count_, slots_, slot_of_;
    std::vector<int> offsets_;
};

Vec3 nearest_image(Vec3 d, double box) {
    for (int a = 0; a < 3; ++a) d[a] -= box * std::nearbyint(d[a] / box);
    return d;
}

// Random sequential addition: uniform trial positions, rejected when closer than σ to a placed one.
std::vector<Vec3> random_positions(int n, double box, double sigma, gsl_rng* rng) {
    CellGrid grid(box, sigma, n);
    std::vector<Vec3> out;
    out.reserve(static_cast<std::size_t>(n));
    for (std::int64_t trials = 0; static_cast<int>(out.size()) < n; ++trials) {
        if (trials > 1000LL * n) throw SimulationError("compressed start: random placement failed");
        const Vec3 p{box * gsl_rng_uniform(rng), box * gsl_rng_uniform(rng), box * gsl_rng_uniform(rng)};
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
    return out;
}

// The positions reordered cell by cell (cells in index order, spheres within a cell in their old
// order), so that spheres near in space are near in memory.
std::vector<Vec3> sorted_by_cell(const std::vector<Vec3>& positions, const CellGrid& grid) {
    const std::size_t cells = static_cast<std::size_t>(grid.per_side()) * grid.per_side() * grid.per_side();
    std::vector<std::int64_t> start(cells + 1, 0);
    std::vector<int> cell(positions.size());
    for (std::size_t i = 0; i < positions.size(); ++i) ++start[(cell[i] = grid.cell_of(positions[i])) + 1];
    for (std::size_t c = 0; c < cells; ++c) start[c + 1] += start[c];
    std::vector<Vec3> out(positions.size());
    for (std::size_t i = 0; i < positions.size(); ++i) out[start[cell[i]]++] = positions[i];
    return out;
}

// Spheres of diameter σ(t) = σ0 + a t in a periodic cube, every sphere moving freely between
// events and keeping its own clock (position r at its own time). Each sphere has one event in the
// calendar: its earliest collision with a sphere of the cells around it, or its crossing into the
// next cell if that comes first. A predicted collision is stale when the partner has collided
// since (its collision count moved on); the sphere is then predicted anew.
class Growth {
public:
    Growth(const std::vector<Vec3>& positions, const std::vector<Vec3>& velocities, double box, double sigma0,
           double rate)
        : grid_(box, sigma0, static_cast<int>(positions.size())), spheres_(positions.size()),
          events_of_(positions.size()), box_(box),
          sigma0_(sigma0), rate_(rate) {
        for (int i = 0; i < size(); ++i) {
            spheres_[i].r = positions[i];
            spheres_[i].v = velocities[i];
            grid_.insert(i, spheres_[i].cell = grid_.cell_of(positions[i]));
        }
        calendar_.reset(size(), 1.0, 0.0);
    }

    int size() const { return static_cast<int>(spheres_.size()); }
    double diameter(double t) const { return sigma0_ + rate_ * t; }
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
        const double t_end = (sigma_end - sigma0_) / rate_;
        const double target_energy = 1.5 * (size() - 1) * temperature;
        kinetic_energy_ = 0.0;
        for (const Sphere& s : spheres_) kinetic_energy_ += 0.5 * dot(s.v, s.v);
        std::int64_t collisions = 0;
        predict_all();
        while (true) {
            const int i = calendar_.top();
            if (i < 0) throw SimulationError("compressed start: no sphere has an event left");
            const double t = calendar_.time_of(i);
            if (t >= t_end) break;
            now_ = t;
            if (++events_ % (1 << 16) == 0 && progress) progress(packing_fraction(diameter(now_)));
            const int j = events_of_[i].partner;
            if (j < 0) {
                cross(i, -1 - j);
            } else if (spheres_[j].collisions != events_of_[i].partner_collisions) {  // partner collided first
                predict(i);
            } else {
                collide(i, j);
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

    // Positions at the end, in [0, L)³ (a sphere may sit a round-off outside its cell).
    std::vector<Vec3> positions() const {
        std::vector<Vec3> out;
        out.reserve(spheres_.size());
        for (const Sphere& s : spheres_) {
            Vec3 p = s.r;
            for (int a = 0; a < 3; ++a) {
                p[a] -= box_ * std::floor(p[a] / box_);
                if (p[a] >= box_) p[a] = 0.0;  // −tiny wraps to L in round-off
            }
            out.push_back(p);
        }
        return out;
    }
private:
    static constexpr int none = std::numeric_limits<int>::min();  // no event (never)

    // What an event reads of a sphere, in one 64-byte record.
    struct alignas(64) Sphere {
        Vec3 r;               // at `time`
        double time = 0.0;
        Vec3 v;
        std::uint32_t collisions = 0;  // bumped at each collision and rescaling: marks predictions stale
        std::int32_t cell = 0;
    };
    static_assert(sizeof(Sphere) == 64);
    // A sphere's scheduled event, read only when it comes due.
    struct Event {
        std::int32_t partner = none;  // >= 0: collision partner; -1 - face: cell crossing; none
        std::uint32_t partner_collisions = 0;
    };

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

    // Time from now_ (i advanced to it) until i leaves its cell, and through which face
    // (2 axis + 1 when upwards). One cell per side has no faces to cross.
    double crossing_time(const Sphere& s, int& face) const {
        face = -1;
        if (grid_.per_side() == 1) return never;
        const auto c = grid_.coordinates_of(s.cell);
        const double w = grid_.width();
        double best = never;
        for (int a = 0; a < 3; ++a) {
            if (s.v[a] == 0.0) continue;
            const bool up = s.v[a] > 0.0;
            const double wall = (c[a] + (up ? 1 : 0)) * w;
            const double t = std::max(0.0, (wall - s.r[a]) / s.v[a]);
            if (t < best) {
                best = t;
                face = 2 * a + (up ? 1 : 0);
            }
        }
        return best;
    }

    void predict(int i) {
        advance(i);
        Sphere& s = spheres_[i];
        int face = -1;
        double best = crossing_time(s, face);
        int event = face >= 0 ? -1 - face : none;
        const double sigma = diameter(now_);
        grid_.for_each_near(s.cell, [&](int j, const Vec3& shift) {
            if (j == i) return;
            const Sphere& o = spheres_[j];
            const Vec3 rj = o.r + (now_ - o.time) * o.v;
            // The cell's image shift, or (fewer than 3 cells per side) the nearest image.
            const Vec3 dr = std::isnan(shift.x) ? nearest_image(s.r - rj, box_) : s.r - (rj + shift);
            const double t = contact_time(dr, s.v - o.v, sigma);
            if (t < best) {
                best = t;
                event = j;
            }
        });
        events_of_[i] = {event, event >= 0 ? spheres_[event].collisions : 0};
        calendar_.schedule(i, now_ + best);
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

    // i moves into the next cell through `face`; across the box's faces its position wraps by L.
    // Nobody's prediction changes: i's velocity and (up to the image) its position are the same.
    void cross(int i, int face) {
        advance(i);
        Sphere& s = spheres_[i];
        auto c = grid_.coordinates_of(s.cell);
        const int axis = face / 2, n = grid_.per_side();
        c[axis] += face % 2 ? 1 : -1;
        if (c[axis] == n) {
            c[axis] = 0;
            s.r[axis] -= box_;
        } else if (c[axis] < 0) {
            c[axis] = n - 1;
            s.r[axis] += box_;
        }
        grid_.remove(i, s.cell);
        grid_.insert(i, s.cell = grid_.cell_at(c));
        predict(i);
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
            ++spheres_[i].collisions;  // every pending prediction is now stale
        }
        predict_all();
    }

    double packing_fraction(double sigma) const {
        return size() * M_PI * sigma * sigma * sigma / (6.0 * box_ * box_ * box_);
    }

    CellGrid grid_;
    std::vector<Sphere> spheres_;
    std::vector<Event> events_of_;
    EventCalendar calendar_;
    double box_, sigma0_, rate_, now_ = 0.0;
    double kinetic_energy_ = 0.0;  // ½ Σ |v|², kept up to date collision by collision
    std::int64_t events_ = 0;
};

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
    const double phi = particles * M_PI / (6.0 * L * L * L);
    CompressedStart out;
    out.start_packing_fraction = std::min(phi, 0.25);
    const double sigma0 = std::cbrt(out.start_packing_fraction / phi);
    // Positions and the growth's velocities from streams of their own (the seed's bits scrambled),
    // so that neither is correlated with the run's velocities, which come from the seed itself.
    const std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)> rng(gsl_rng_alloc(gsl_rng_mt19937), gsl_rng_free);
    gsl_rng_set(rng.get(), c.seed ^ 0x5bd1e995UL);
    const std::vector<Vec3> positions =
        sorted_by_cell(random_positions(particles, L, sigma0, rng.get()), CellGrid(L, sigma0, particles));
    // 10^4 collisions per sphere: far more than growth to phi = 0.6 takes at the default rate.
    GrowthResult grown = grow_spheres(positions, growth_velocities(particles, c.temperature, c.seed ^ 0x9e3779b9UL), L,
                                      sigma0, c.growth_rate, 1.0 + 1e-9, c.temperature, 10000LL * particles, c.progress);
    out.collisions = grown.collisions;
    out.events = grown.events;
    out.positions = sorted_by_cell(grown.positions, CellGrid(L, sigma0, particles));
    return out;
}

}  // namespace edmd
