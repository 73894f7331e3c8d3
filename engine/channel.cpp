#include "channel.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "kernels.hpp"
#include "simulation_internal.hpp"
#include "wall_kernels.hpp"

namespace edmd {

using simulation_internal::collapse_count;
using simulation_internal::collapse_interval;
using simulation_internal::describe_time;
using simulation_internal::events_per_bucket;
using simulation_internal::overlap_noise;

namespace {

// Faces of a cell: 0 −x, 1 +x, 2 −y, 3 +y, 4 −z, 5 +z; face_crossing_time (wall_kernels.hpp) finds when.
int wrap(int index, int count, int& image) {
    image = index < 0 ? -1 : (index >= count ? 1 : 0);
    return index - image * count;
}

}  // namespace

Channel::Channel(ChannelScene scene, const CollisionRule& rule, std::vector<Vec3> positions,
                 std::vector<Vec3> velocities)
    : scene_(std::move(scene)), rule_(rule) {
    const double L = scene_.length, H = scene_.width;
    if (!(L >= 3.0) || !(H >= 3.0))
        throw std::invalid_argument("the channel needs an edge and a width of at least 3 d (cells of 1 d, 3 per edge)");
    if (positions.size() != velocities.size()) throw std::invalid_argument("positions and velocities differ in number");
    cells_x_ = static_cast<int>(std::floor(L));
    cells_y_ = static_cast<int>(std::floor(H));
    cell_width_x_ = L / cells_x_;
    cell_width_y_ = H / cells_y_;
    const std::size_t cells = static_cast<std::size_t>(cells_x_) * cells_x_ * cells_y_;
    cell_spheres_.resize(cells);
    cell_beads_.resize(cells);
    for (std::size_t b = 0; b < scene_.beads.size(); ++b)
        cell_beads_[static_cast<std::size_t>(cell_of(scene_.beads[b]))].push_back(static_cast<std::int32_t>(b));
    const std::size_t n = positions.size();
    particles_.resize(n);
    events_.resize(n);
    images_.assign(n, {0, 0});
    last_collision_.assign(n, -never);
    rapid_collisions_.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3 r = positions[i];
        if (!(r.y >= 0.5 - 1e-9 && r.y <= H - 0.5 + 1e-9) || !(r.x >= 0.0 && r.x < L) || !(r.z >= 0.0 && r.z < L))
            throw std::invalid_argument("sphere " + std::to_string(i) + " is outside the channel");
        particles_[i].position = r;
        particles_[i].velocity = velocities[i];
        particles_[i].cell = cell_of(r);
        place_in_cell(static_cast<int>(i));
    }
    check_start();
    calendar_.reset(size(), 1.0, now_);
    double horizon_sum = 0.0;
    int finite = 0;
    for (int i = 0; i < size(); ++i) {
        predict(i);
        const double t = calendar_.time_of(i);
        if (std::isfinite(t)) horizon_sum += t, ++finite;
    }
    // Buckets of about events_per_bucket events: the mean time to a sphere's event over N.
    if (finite > 0 && horizon_sum > 0.0) calendar_.retune(events_per_bucket * horizon_sum / finite / size(), now_);
    next_retune_ = 16 * static_cast<std::int64_t>(size());
}

// A start in which two spheres, or a sphere and a bead, overlap by more than the round-off of a
// packing would let them pass through each other: refused, naming them.
void Channel::check_start() const {
    auto apart = [&](Vec3 a, Vec3 b) { return norm(nearest_separation(a, b)); };
    for (int i = 0; i < size(); ++i) {
        const Particle& p = particles_[i];
        const int cx = p.cell % cells_x_, cy = (p.cell / cells_x_) % cells_y_, cz = p.cell / (cells_x_ * cells_y_);
        for (int oz = -1; oz <= 1; ++oz)
            for (int oy = -1; oy <= 1; ++oy)
                for (int ox = -1; ox <= 1; ++ox) {
                    if (cy + oy < 0 || cy + oy >= cells_y_) continue;
                    int image = 0;
                    const std::size_t cell = static_cast<std::size_t>(
                        (wrap(cz + oz, cells_x_, image) * cells_y_ + cy + oy) * cells_x_ + wrap(cx + ox, cells_x_, image));
                    for (const std::int32_t j : cell_spheres_[cell])
                        if (j > i && apart(p.position, particles_[j].position) < 1.0 - 1e-9)
                            throw SimulationError("the channel's start overlaps: spheres " + std::to_string(i) + " and " +
                                                  std::to_string(j) + " are " + describe_time(apart(p.position, particles_[j].position)) + " d apart");
                    for (const std::int32_t b : cell_beads_[cell])
                        if (apart(p.position, scene_.beads[static_cast<std::size_t>(b)]) < 1.0 - 1e-9)
                            throw SimulationError("the channel's start overlaps: sphere " + std::to_string(i) + " and bead " +
                                                  std::to_string(b) + " are " +
                                                  describe_time(apart(p.position, scene_.beads[static_cast<std::size_t>(b)])) + " d apart");
                }
    }
}

Vec3 Channel::nearest_separation(Vec3 a, Vec3 b) const {
    Vec3 d = a - b;
    d.x -= scene_.length * std::round(d.x / scene_.length);
    d.z -= scene_.length * std::round(d.z / scene_.length);
    return d;
}

int Channel::cell_of(Vec3 r) const {
    auto index = [](double x, double width, int count) {
        return std::clamp(static_cast<int>(std::floor(x / width)), 0, count - 1);
    };
    const int cx = index(r.x, cell_width_x_, cells_x_), cy = index(r.y, cell_width_y_, cells_y_),
              cz = index(r.z, cell_width_x_, cells_x_);
    return (cz * cells_y_ + cy) * cells_x_ + cx;
}

void Channel::place_in_cell(int i) { cell_spheres_[static_cast<std::size_t>(particles_[i].cell)].push_back(i); }

void Channel::remove_from_cell(int i) {
    auto& spheres = cell_spheres_[static_cast<std::size_t>(particles_[i].cell)];
    const auto where = std::find(spheres.begin(), spheres.end(), i);
    *where = spheres.back();
    spheres.pop_back();
}

Vec3 Channel::position_of(const Particle& p, double t) const {
    return accelerated_position(p.position, p.velocity, {scene_.gravity, 0.0, 0.0}, t - p.time);
}

Vec3 Channel::velocity_of(const Particle& p, double t) const {
    Vec3 v = p.velocity;
    v.x += scene_.gravity * (t - p.time);
    return v;
}

void Channel::advance(int i) {
    Particle& p = particles_[i];
    p.position = position_of(p, now_);
    p.velocity = velocity_of(p, now_);
    p.time = now_;
}

double Channel::crossing_time(const Particle& p, int& face) const {
    const int cx = p.cell % cells_x_, cy = (p.cell / cells_x_) % cells_y_, cz = p.cell / (cells_x_ * cells_y_);
    const double g = scene_.gravity;
    double best = never;
    auto offer = [&](double t, int f) {
        if (t < best) best = t, face = f;
    };
    offer(face_crossing_time(p.position.x, p.velocity.x, g, cx * cell_width_x_, -1), 0);
    offer(face_crossing_time(p.position.x, p.velocity.x, g, (cx + 1) * cell_width_x_, 1), 1);
    if (cy > 0) offer(face_crossing_time(p.position.y, p.velocity.y, 0.0, cy * cell_width_y_, -1), 2);
    if (cy < cells_y_ - 1) offer(face_crossing_time(p.position.y, p.velocity.y, 0.0, (cy + 1) * cell_width_y_, 1), 3);
    offer(face_crossing_time(p.position.z, p.velocity.z, 0.0, cz * cell_width_x_, -1), 4);
    offer(face_crossing_time(p.position.z, p.velocity.z, 0.0, (cz + 1) * cell_width_x_, 1), 5);
    return best;
}

// The earliest of: the next cell crossing, a collision with a free sphere or a bead in the 27
// cells around, contact with the plate or the wall. Sphere i is at now_.
void Channel::predict(int i) {
    const Particle& p = particles_[i];
    const double L = scene_.length, H = scene_.width;
    const Vec3 gravity{scene_.gravity, 0.0, 0.0};
    Event event;
    int face = -1;
    double best = crossing_time(p, face);
    event.kind = crossing;
    event.partner = face;
    const int cx = p.cell % cells_x_, cy = (p.cell / cells_x_) % cells_y_, cz = p.cell / (cells_x_ * cells_y_);
    for (int oz = -1; oz <= 1; ++oz)
        for (int oy = -1; oy <= 1; ++oy) {
            const int ny = cy + oy;
            if (ny < 0 || ny >= cells_y_) continue;  // no cells beyond the walls
            for (int ox = -1; ox <= 1; ++ox) {
                int image_x = 0, image_z = 0;
                const int nx = wrap(cx + ox, cells_x_, image_x), nz = wrap(cz + oz, cells_x_, image_z);
                const std::size_t cell = static_cast<std::size_t>((nz * cells_y_ + ny) * cells_x_ + nx);
                // The neighbour cell's spheres as seen from i: their image beside i's cell.
                const Vec3 shift{image_x * L, 0.0, image_z * L};
                for (const std::int32_t j : cell_spheres_[cell]) {
                    if (j == i) continue;
                    const Particle& q = particles_[j];
                    const double t = predict_collision(position_of(q, now_) + shift - p.position,
                                                       velocity_of(q, now_) - p.velocity, best);
                    if (t < best) {
                        best = t;
                        event = {pair, j, q.collisions};
                    }
                }
                for (const std::int32_t b : cell_beads_[cell]) {
                    const double t =
                        predict_fixed_contact(p.position - (scene_.beads[static_cast<std::size_t>(b)] + shift),
                                              p.velocity, gravity, best);
                    if (t < best) {
                        best = t;
                        event = {bead, b, 0};
                    }
                }
            }
        }
    // The flat walls: contact planes at y = ½ (the plate) and y = H − ½; gravity lies in them.
    if (p.velocity.y < 0.0) {
        const double t = std::max(0.0, (p.position.y - 0.5) / -p.velocity.y);
        if (t < best) best = t, event = {plate, -1, 0};
    } else if (p.velocity.y > 0.0) {
        const double t = std::max(0.0, (H - 0.5 - p.position.y) / p.velocity.y);
        if (t < best) best = t, event = {wall, -1, 0};
    }
    events_[static_cast<std::size_t>(i)] = event;
    calendar_.schedule(i, now_ + best);
}

double Channel::next_event_time() {
    const int i = calendar_.top();
    return i < 0 ? never : calendar_.time_of(i);
}

ChannelStep Channel::step() {
    const int i = calendar_.top();
    if (i < 0) throw SimulationError("the channel has no event left");
    now_ = calendar_.time_of(i);
    ++counters_.events;
    const Event e = events_[static_cast<std::size_t>(i)];
    ChannelStep done{static_cast<ChannelStep::Kind>(e.kind), now_, i, e.partner};
    advance(i);
    switch (e.kind) {
        case crossing:
            cross(i, e.partner);
            break;
        case pair:
            if (particles_[e.partner].collisions != e.partner_collisions) {
                ++counters_.stale;  // the partner collided first
                done.kind = ChannelStep::stale;
                break;
            }
            advance(e.partner);
            collide_pair(i, e.partner);
            predict(e.partner);
            break;
        case bead:
            collide_bead(i, e.partner);
            break;
        default:
            collide_wall(i, static_cast<Kind>(e.kind));
    }
    predict(i);
    if (counters_.events >= next_retune_) retune_calendar();
    return done;
}

void Channel::run_collisions(std::int64_t count) {
    const std::int64_t target = counters_.collisions + count;
    while (counters_.collisions < target) step();
}

void Channel::cross(int i, int face) {
    Particle& p = particles_[i];
    int c[3] = {p.cell % cells_x_, (p.cell / cells_x_) % cells_y_, p.cell / (cells_x_ * cells_y_)};
    const int axis = face / 2, step = face % 2 == 0 ? -1 : 1;
    remove_from_cell(i);
    c[axis] += step;
    if (axis != 1) {  // x and z wrap; y never leaves its cells (the walls come first)
        int image = 0;
        c[axis] = wrap(c[axis], cells_x_, image);
        p.position[axis] -= image * scene_.length;
        images_[static_cast<std::size_t>(i)][axis == 0 ? 0 : 1] += image;
    }
    p.cell = (c[2] * cells_y_ + c[1]) * cells_x_ + c[0];
    place_in_cell(i);
    ++counters_.crossings;
}

double Channel::restitution_for(int i, int j) const {
    if (rule_.tc_time > 0.0 &&
        (now_ - last_collision_[i] < rule_.tc_time || (j >= 0 && now_ - last_collision_[j] < rule_.tc_time)))
        return 1.0;  // TC model (Luding & McNamara 1998), as in the periodic engine
    return rule_.restitution;
}

// After every collision of sphere k: inelastic collapse is ten collisions in a row within 1e-9 τ
// (simulation_internal.hpp); the run stops with the advice the periodic engine gives.
void Channel::count_collision(int k) {
    ++particles_[k].collisions;
    rapid_collisions_[k] = now_ - last_collision_[k] < collapse_interval ? rapid_collisions_[k] + 1 : 0;
    last_collision_[k] = now_;
    if (rapid_collisions_[k] >= collapse_count)
        throw SimulationError(rapid_collisions_message(k, collapse_count, collapse_interval, describe_time(now_),
                                                       rule_.restitution));
}

void Channel::check_overlap(double overlap) {
    if (overlap > overlap_noise) ++counters_.overlaps;
    counters_.max_overlap = std::max(counters_.max_overlap, overlap);
    if (overlap > rule_.overlap_tolerance)
        throw SimulationError("overlap of " + describe_time(overlap) + " d at t = " + describe_time(now_) +
                              " in the channel, beyond [run] overlap_tolerance");
}

void Channel::collide_pair(int i, int j) {
    Particle &p = particles_[i], &q = particles_[j];
    const Vec3 separation = nearest_separation(p.position, q.position);  // the image in contact
    check_overlap(1.0 - norm(separation));
    const CollisionOutcome out = resolve_collision(restitution_for(i, j), separation, p.velocity - q.velocity);
    p.velocity += out.delta_v_i;
    q.velocity -= out.delta_v_i;
    sums_.dissipated += out.energy_lost;
    count_collision(i);
    count_collision(j);
    ++counters_.collisions;
}

void Channel::collide_bead(int i, int b) {
    Particle& p = particles_[i];
    const Vec3 separation = nearest_separation(p.position, scene_.beads[static_cast<std::size_t>(b)]);
    check_overlap(1.0 - norm(separation));
    Vec3 impulse;
    sums_.dissipated += resolve_fixed_collision(restitution_for(i, -1), separation, p.velocity, impulse);
    sums_.bead_impulse += impulse;
    count_collision(i);
    ++counters_.collisions;
}

void Channel::collide_wall(int i, Kind which) {
    Particle& p = particles_[i];
    const bool at_plate = which == plate;
    check_overlap(at_plate ? 0.5 - p.position.y : p.position.y - (scene_.width - 0.5));
    const double e = restitution_for(i, -1), vy = p.velocity.y;
    const Vec3 impulse{0.0, (1.0 + e) * vy, 0.0};  // what the wall takes
    p.velocity.y = -e * vy;
    sums_.dissipated += 0.5 * (1.0 - e * e) * vy * vy;
    (at_plate ? sums_.plate_impulse : sums_.wall_impulse) += impulse;
    count_collision(i);
    ++counters_.collisions;
}

void Channel::retune_calendar() {
    // Buckets of about events_per_bucket events at the rate since the last retune.
    const double rate = static_cast<double>(counters_.events) / std::max(now_, 1e-300);
    if (rate > 0.0 && std::isfinite(rate)) calendar_.retune(events_per_bucket / rate, now_);
    next_retune_ = counters_.events + 16 * static_cast<std::int64_t>(size());
}

Vec3 Channel::position_at(int i, double t) const { return position_of(particles_[i], t); }

bool Channel::in_own_cell(int i, double t, double tolerance) const {
    const Particle& p = particles_[i];
    const Vec3 r = position_of(p, t);
    const int c[3] = {p.cell % cells_x_, (p.cell / cells_x_) % cells_y_, p.cell / (cells_x_ * cells_y_)};
    const double width[3] = {cell_width_x_, cell_width_y_, cell_width_x_};
    for (int axis = 0; axis < 3; ++axis)
        if (r[axis] < c[axis] * width[axis] - tolerance || r[axis] > (c[axis] + 1) * width[axis] + tolerance) return false;
    return true;
}

Vec3 Channel::continuous_position_at(int i, double t) const {
    Vec3 r = position_of(particles_[i], t);
    r.x += images_[static_cast<std::size_t>(i)][0] * scene_.length;
    r.z += images_[static_cast<std::size_t>(i)][1] * scene_.length;
    return r;
}

Vec3 Channel::velocity_at(int i, double t) const { return velocity_of(particles_[i], t); }

double Channel::kinetic_energy_at(double t) const {
    double sum = 0.0;
    for (const Particle& p : particles_) {
        const Vec3 v = velocity_of(p, t);
        sum += dot(v, v);
    }
    return 0.5 * sum;
}

Vec3 Channel::momentum_at(double t) const {
    Vec3 sum;
    for (const Particle& p : particles_) sum += velocity_of(p, t);
    return sum;
}

void Channel::begin_averaging() {
    sums_ = ChannelSums{};
    sums_.start_time = now_;
    sums_.start_collisions = counters_.collisions;
    start_x_sum_ = 0.0;
    for (int i = 0; i < size(); ++i) start_x_sum_ += continuous_position_at(i, now_).x;
}

ChannelSums Channel::sums_at(double t) const {
    ChannelSums out = sums_;
    double x_sum = 0.0;
    for (int i = 0; i < size(); ++i) x_sum += continuous_position_at(i, t).x;
    out.gravity_work = scene_.gravity * (x_sum - start_x_sum_);  // ∫ g Σ v_x dt
    return out;
}

void Channel::save(StateWriter& out) const {
    out.put(now_);
    out.put(particles_);
    out.put(events_);
    out.put(images_);
    out.put(last_collision_);
    out.put(rapid_collisions_);
    for (const auto& spheres : cell_spheres_) out.put(spheres);  // their order, which the scans follow
    std::vector<double> times(particles_.size());
    for (int i = 0; i < size(); ++i) times[static_cast<std::size_t>(i)] = calendar_.time_of(i);
    out.put(times);
    out.put(calendar_.bucket_width());
    out.put(counters_);
    out.put(sums_);
    out.put(start_x_sum_);
    out.put(next_retune_);
}

void Channel::restore(StateReader& in) {
    in.get(now_);
    in.get(particles_);
    in.get(events_);
    in.get(images_);
    in.get(last_collision_);
    in.get(rapid_collisions_);
    for (auto& spheres : cell_spheres_) in.get(spheres);
    std::vector<double> times;
    in.get(times);
    double width = 1.0;
    in.get(width);
    if (times.size() != particles_.size() || events_.size() != particles_.size())
        throw CheckpointError("the channel's checkpoint holds another number of spheres");
    calendar_.reset(size(), width, now_);
    for (int i = 0; i < size(); ++i) calendar_.schedule(i, times[static_cast<std::size_t>(i)]);
    in.get(counters_);
    in.get(sums_);
    in.get(start_x_sum_);
    in.get(next_retune_);
}

}  // namespace edmd
