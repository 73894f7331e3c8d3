// THE HOT PATH of the engine: one event after another (step), collisions and cell crossings, the
// predictions and the scans of neighbours they make, and the reads ahead that hide memory latency.
// Everything here is compiled into one translation unit so that the compiler inlines across it.
// Before and after any change here, run the engine benchmark in paired runs (bench/engine.sh,
// `make bench`; at least SIZES="4000 32000" REPEATS=3) and compare the medians.
#include "simulation_internal.hpp"
#include <numbers>
#include <type_traits>
#include "kernels.hpp"

namespace edmd {

using namespace simulation_internal;

void Simulation::insert_in_cell(int i, int cell, bool cells_grow) {
    int& count = cell_count_[cell];
    if (count == cell_capacity_ && cells_grow) cell_capacity_ = widen_blocks(cell_slots_, cell_count_, cell_capacity_, -1);
    if (count == cell_capacity_)
        throw SimulationError("more spheres in one cell than fit without overlapping: sphere " + std::to_string(identity_[i]) +
                              " overlaps its neighbours");
    particles_[i].cell = cell;
    cell_slots_[static_cast<std::size_t>(cell) * cell_capacity_ + count] = i;
    slot_in_cell_[i] = count;
    ++count;
}

void Simulation::remove_from_cell(int i) {
    const int cell = particles_[i].cell;
    std::int32_t* slots = &cell_slots_[static_cast<std::size_t>(cell) * cell_capacity_];
    const int last = --cell_count_[cell];
    const int moved = slots[last];
    slots[slot_in_cell_[i]] = moved;
    slot_in_cell_[moved] = slot_in_cell_[i];
}

void Simulation::advance(int i) {
    Particle& p = particles_[i];
    const double dt = now_ - p.time;
    if (dt <= 0.0) return;
    affine_free_x_[i] += add_kinetic_integral(p, p.time, now_, sums_.kinetic);
    p.position += dt * p.velocity;
    p.time = now_;
}

double Simulation::crossing_time(int i, const std::array<int, 3>& index, int& face) const {
    const Particle& p = particles_[i];
    const int n = boundary_.cells;
    const double w = boundary_.cell_width;
    double best = never;
    face = 0;  // a sphere at rest never crosses: its "crossing" of face 0 is scheduled at +inf
    for (int axis = 0; axis < 3; ++axis) {
        const double v = p.velocity[axis];
        double t;
        if (v > 0.0) {
            const double upper = index[axis] == n - 1 ? boundary_.box_length : (index[axis] + 1) * w;
            t = (upper - p.position[axis]) / v;
        } else if (v < 0.0) {
            t = (index[axis] * w - p.position[axis]) / v;
        } else {
            continue;
        }
        t = std::max(t, 0.0);
        if (t < best) {
            best = t;
            face = 2 * axis + (v > 0.0 ? 1 : 0);
        }
    }
    return best;
}

// Appends a cell's particles to the gathered list, all needing image shift `shift`. The whole
// capacity is copied and the count added, so the varying number of particles per cell costs no
// unpredictable branch (a loop over each cell's members mispredicts its exit about once per cell).
[[gnu::always_inline]] inline void Simulation::gather(int cell, int shift) {
    const std::int32_t* slots = &cell_slots_[static_cast<std::size_t>(cell) * cell_capacity_];
    std::int32_t* out = &gathered_[gathered_count_];
    for (int k = 0; k < cell_capacity_; k += 4) std::memcpy(out + k, slots + k, 4 * sizeof(std::int32_t));
    if (shift >= 0) std::memset(&gathered_shift_[gathered_count_], shift, cell_capacity_);
    gathered_count_ += cell_count_[cell];
}

int Simulation::add_shift(Vec3 shift, double shift_vx) {
    shift_table_[shift_count_] = shift;
    shift_vx_table_[shift_count_] = shift_vx;
    return shift_count_++;
}

// The two earliest collisions of particle i with `count` candidates, in two passes over chunks:
// the first, free of data-dependent branches, keeps the candidates that approach and could meet i
// before the horizon known at the chunk's start (the prefilter of predict_collision); the second
// predicts those few, in candidate order, against the horizon as it shrinks. A horizon larger than
// need be only lets more pairs through to the exact test, so the candidates found, and their
// order, are those of a single pass. separation(k, dr, dv) gives candidate k's relative position
// and velocity, partner(k) its index (-1: not a partner, as i itself among a cell's members).
template <int chunk, typename Separation, typename Partner>
void Simulation::offer_nearest(int count, const Separation& separation, const Partner& partner, Candidates& found) {
    int near[chunk];
    for (int start = 0; start < count; start += chunk) {
        const int end = std::min(count, start + chunk);
        const double horizon = found.second;
        int kept = 0;
        for (int k = start; k < end; ++k) {
            Vec3 dr, dv;
            separation(k, dr, dv);
            const double b = dot(dr, dv);
            const double c = dot(dr, dr) - 1.0;
            near[kept] = k;
            kept += may_meet_before(b, c, horizon) & (partner(k) >= 0);
        }
        for (int m = 0; m < kept; ++m) {
            Vec3 dr, dv;
            separation(near[m], dr, dv);
            found.offer(predict_collision(dr, dv, found.second), partner(near[m]));
        }
    }
}

// The innermost loop of the engine: every gathered neighbour against particle i (at now). Inner
// cells need no image shifts (shifted = false), and that loop is kept free of the shift lookups.
template <bool shifted>
void Simulation::evaluate_gathered(int i, Vec3 ri, Vec3 vi, Candidates& found) const {
    // Ask for every neighbour's record at once: the loads overlap instead of queueing one by one
    // behind the arithmetic (large systems do not fit in cache).
    for (int k = 0; k < gathered_count_; ++k) __builtin_prefetch(&particles_[gathered_[k]]);
    auto separation = [&](int k, Vec3& dr, Vec3& dv) {
        dr = position_of(gathered_[k], now_) - ri;
        dv = particles_[gathered_[k]].velocity - vi;
        if constexpr (shifted) {
            dr += shift_table_[gathered_shift_[k]];
            dv.x += shift_vx_table_[gathered_shift_[k]];
        }
    };
    auto partner = [&](int k) { return gathered_[k] == i ? -1 : gathered_[k]; };
    offer_nearest<32>(gathered_count_, separation, partner, found);
}

// Gathers `count` cell columns across the sheared boundary, starting at raw column `first_raw`
// (raw columns run past the box edge; their images carry whole box shifts). side = +1: the particle
// is in the top row and sees the bottom row's images at y + L, x + Δ; side = -1 the reverse.
void Simulation::gather_sheared_columns(int cz, int first_raw, int count, int side) {
    const int n = boundary_.cells;
    const double L = boundary_.box_length;
    const int facing_row = side > 0 ? 0 : n - 1;
    const double offset = side * boundary_.offset(now_);
    const double shift_vx = side * boundary_.image_speed();
    for (int dz = -1; dz <= 1; ++dz) {
        const int rz = cz + dz;
        const int z_wraps = floor_div(rz, n);
        const int z = rz - z_wraps * n;
        for (int q = 0; q < count; ++q) {
            const int raw = first_raw + q;
            const int x_wraps = floor_div(raw, n);
            const int x = raw - x_wraps * n;
            gather((z * n + facing_row) * n + x, add_shift({offset + x_wraps * L, side * L, z_wraps * L}, shift_vx));
        }
    }
}

// Cell lists: the next cell crossing, and the collisions with the spheres of the 27 cells around.
[[gnu::always_inline]] inline double Simulation::scan_neighbours(int i, const Particle& p, int& face, Candidates& found, CellScan) {
    const int n = boundary_.cells;
    const std::array<int, 3> index = coordinates_of(p.cell);
    const auto [cx, cy, cz] = index;
    const double crossing = crossing_time(i, index, face);
    found = Candidates{crossing, crossing};  // a collision after the crossing need not be known yet
    gathered_count_ = 0;
    shift_count_ = 0;
    if (cx > 0 && cx < n - 1 && cy > 0 && cy < n - 1 && cz > 0 && cz < n - 1) {
        // An inner cell: no periodic or sheared images among its neighbours.
        for (const int step : stencil_offsets_) gather(p.cell + step, -1);
        evaluate_gathered<false>(i, p.position, p.velocity, found);
    } else {
        predict_near_boundary(cx, cy, cz);
        evaluate_gathered<true>(i, p.position, p.velocity, found);
    }
    return crossing;
}

// Neighbour lists: the exit from the shell, and the collisions with the spheres of i's list.
[[gnu::always_inline]] inline double Simulation::scan_neighbours(int i, const Particle& p, int& face, Candidates& found, ShellLists) {
    const double exit = shell_exit_time(i);
    face = shell_exit_face;
    found = Candidates{exit, exit};  // a collision after the exit need not be known yet
    evaluate_list(i, p.position, p.velocity, found);
    return exit;
}

void Simulation::predict(int i) { lists_ ? predict_with<ShellLists>(i) : predict_with<CellScan>(i); }

template <typename Search>
void Simulation::predict_with(int i) {
    ++counters_.scans;
    const Particle& p = particles_[i];  // already advanced to now_
    int face = -1;
    Candidates found{never, never};
    // The next change of neighbourhood (a cell crossing, or the shell exit) and the collisions before it.
    const double crossing = scan_neighbours(i, p, face, found, Search{});
    Plan& plan = plans_[i];
    plan.crossing_time = now_ + crossing;
    plan.crossing_face = face;
    plan.complete = true;
    plan.backup_partner = found.second_partner;
    if (found.second_partner >= 0) {
        plan.backup_time = now_ + found.second;
        plan.backup_collisions = particles_[found.second_partner].collisions;
    }
    if (found.first_partner >= 0) {
        events_[i] = Event{found.first_partner, particles_[found.first_partner].collisions};
        calendar_.schedule(i, now_ + found.first);
    } else {
        events_[i] = Event{-1 - face, 0};
        calendar_.schedule(i, plan.crossing_time);
    }
}

// After particle i's scheduled collision turned stale: schedule what its last scan found next, if
// that is still known to be right (the runner-up's partner has not collided since, or no other
// collision comes before the crossing). False when a new scan is needed.
bool Simulation::take_backup(int i) {
    Plan& plan = plans_[i];
    if (plan.backup_partner >= 0) {
        if (particles_[plan.backup_partner].collisions != plan.backup_collisions) return false;
        events_[i] = Event{plan.backup_partner, plan.backup_collisions};
        calendar_.schedule(i, plan.backup_time);
        plan.backup_partner = -1;
        plan.complete = false;  // what came after the runner-up was not kept
        return true;
    }
    if (!plan.complete) return false;
    events_[i] = Event{-1 - plan.crossing_face, 0};
    calendar_.schedule(i, plan.crossing_time);
    return true;
}

void Simulation::predict_near_boundary(int cx, int cy, int cz) {
    const int n = boundary_.cells;
    const double L = boundary_.box_length;
    const bool sheared = boundary_.sheared();
    const int k = boundary_.column_shift();
    for (int dy = -1; dy <= 1; ++dy) {
        const int ry = cy + dy;
        if (sheared && ry == n) {
            gather_sheared_columns(cz, cx - k - 2, 4, +1);
            continue;
        }
        if (sheared && ry == -1) {
            gather_sheared_columns(cz, cx + k - 1, 4, -1);
            continue;
        }
        const int y_wraps = floor_div(ry, n);
        const int y = ry - y_wraps * n;
        for (int dz = -1; dz <= 1; ++dz) {
            const int rz = cz + dz;
            const int z_wraps = floor_div(rz, n);
            const int z = rz - z_wraps * n;
            for (int dx = -1; dx <= 1; ++dx) {
                const int rx = cx + dx;
                const int x_wraps = floor_div(rx, n);
                const int x = rx - x_wraps * n;
                gather((z * n + y) * n + x, add_shift({x_wraps * L, y_wraps * L, z_wraps * L}, 0.0));
            }
        }
    }
}

// Prefetching: in a system larger than the cache every event starts with misses on records
// nobody could know in advance, unless the events to come are read ahead. An event's reads form
// chains three deep: the sphere's records (particle, event, plan, list); the listed neighbours and
// the partner's records; the partner's neighbours. So each step asks for the first link of the
// events due soon (the heap root's two children, one item of the next bucket), the second of the
// likely next event, and the third of this event. No result depends on it.
template <typename Search>
void Simulation::prefetch_records(int i) const {
    __builtin_prefetch(&particles_[i]);
    __builtin_prefetch(&events_[i]);
    __builtin_prefetch(&plans_[i]);
    __builtin_prefetch(&affine_free_x_[i]);
    calendar_.prefetch(i);
    prefetch_list(i, Search{});
}

void Simulation::prefetch_list(int i, ShellLists) const {
    __builtin_prefetch(&centre_[i]);
    __builtin_prefetch(&list_count_[i]);
    const std::int32_t* entries = &list_[static_cast<std::size_t>(i) * list_capacity_];
    __builtin_prefetch(entries);
    __builtin_prefetch(entries + list_capacity_ - 1);
}

void Simulation::prefetch_neighbours(int i, ShellLists) const {
    const std::int32_t* entries = &list_[static_cast<std::size_t>(i) * list_capacity_];
    const int count = list_count_[i];
    for (int k = 0; k < count; ++k) __builtin_prefetch(&particles_[entries[k] >> 5]);
}

template <typename Search>
void Simulation::prefetch_ahead(int i) {
    calendar_.visit_upcoming([this](int item) { prefetch_records<Search>(item); });
    if (const int next = calendar_.likely_next(); next >= 0) {
        prefetch_neighbours(next, Search{});
        if (events_[next].partner >= 0) prefetch_records<Search>(events_[next].partner);
        if (plans_[next].backup_partner >= 0) __builtin_prefetch(&particles_[plans_[next].backup_partner]);
    }
    if (events_[i].partner >= 0) prefetch_neighbours(events_[i].partner, Search{});
}

// The neighbour search is chosen here, once per event; below, each kind of search has its own
// copy of the hot path.
StepResult Simulation::step() {
    if (lists_) return step_with<ShellLists>();
    return step_with<CellScan>();
}

template <typename Search>
StepResult Simulation::step_with() {
    if (counters_.events >= next_reorder_) reorder(true);
    if (counters_.events >= next_retune_) retune_calendar();
    const int i = calendar_.top();
    if (size() >= rule_.read_ahead_from && i >= 0) prefetch_ahead<Search>(i);
    const double t_event = i >= 0 ? calendar_.time_of(i) : never;
    const double t_shift = boundary_.next_epoch_time();
    if (i < 0 && !std::isfinite(t_shift))
        throw SimulationError("no event is left to happen: every sphere is at rest");
    ++counters_.events;
    if (t_shift <= t_event) {
        now_ = std::max(now_, t_shift);
        shift_boundary();
        return {EventKind::boundary_shift, time()};
    }
    now_ = std::max(now_, t_event);  // round-off must never move time backwards
    const Event event = events_[i];
    if (event.partner >= 0) {
        const int j = event.partner;
        if (particles_[j].collisions != event.partner_collisions) {
            ++counters_.stale;
            if (!take_backup(i)) {
                advance(i);
                predict_with<Search>(i);
            }
            return {EventKind::stale, time(), identity_[i]};
        }
        collide<Search>(i, j);
        return {EventKind::collision, time(), identity_[i], identity_[j]};
    }
    return change_neighbourhood(i, -1 - event.partner, Search{});
}

StepResult Simulation::change_neighbourhood(int i, int face, CellScan) {
    cross(i, face);
    return {EventKind::cell_crossing, time(), identity_[i]};
}

StepResult Simulation::change_neighbourhood(int i, int, ShellLists) {
    rebuild(i);
    return {EventKind::shell_exit, time(), identity_[i]};
}

void Simulation::run_collisions(std::int64_t count) {
    const std::int64_t target = counters_.collisions + count;
    while (counters_.collisions < target) step();
}

template <typename Search>
void Simulation::collide(int i, int j) {
    advance(i);
    advance(j);
    Particle& a = particles_[i];
    Particle& b = particles_[j];
    // The nearest image of j: at contact it is 1 d away and every other image at least L - 1 > 2.
    // An image across the sheared boundary also moves at ± γ̇ L in x.
    const common::Separation image = common::nearest_image(a.position.x - b.position.x, a.position.y - b.position.y,
                                                           a.position.z - b.position.z, boundary_.image_box(now_));
    const Vec3 dr = {image.x, image.y, image.z};
    Vec3 g = a.velocity - b.velocity;
    if (boundary_.sheared()) g.x -= image.y_images * boundary_.image_speed();

    const double distance2 = dot(dr, dr);
    if (distance2 < 1.0) {
        const double overlap = 1.0 - std::sqrt(distance2);
        counters_.max_overlap = std::max(counters_.max_overlap, overlap);
        if (overlap > overlap_noise) ++counters_.overlaps;
        if (overlap > rule_.overlap_tolerance) {
            std::ostringstream os;
            os << "spheres " << identity_[i] << " and " << identity_[j] << " overlap by " << overlap << " d at t = " << describe_time(now_)
               << ", beyond [run] overlap_tolerance = " << rule_.overlap_tolerance;
            throw SimulationError(os.str());
        }
    }
    double restitution = rule_.restitution;
    if (rule_.tc_time > 0.0 &&
        (now_ - last_collision_[i] < rule_.tc_time || now_ - last_collision_[j] < rule_.tc_time))
        restitution = 1.0;  // TC model (Luding & McNamara 1998): no dissipation within tc_time
    // Counted for grazing contacts too: should round-off keep a touching pair "approaching" in the
    // prediction but "separating" here, time would stop; the count ends that with an error.
    for (const int k : {i, j}) {
        rapid_collisions_[k] = now_ - last_collision_[k] < collapse_interval ? rapid_collisions_[k] + 1 : 0;
        last_collision_[k] = now_;
        if (rapid_collisions_[k] >= collapse_count) {
            throw SimulationError(rapid_collisions_message(identity_[k], collapse_count, collapse_interval,
                                                           describe_time(now_), rule_.restitution));
        }
    }
    if (dot(dr, g) >= 0.0) {
        // Round-off turned a grazing approach into separation: nothing to resolve.
        ++counters_.stale;
        predict_with<Search>(i);
        predict_with<Search>(j);
        return;
    }

    const CollisionOutcome out = resolve_collision(restitution, dr, g);
    a.velocity += out.delta_v_i;
    b.velocity -= out.delta_v_i;
    sums_.dissipated += out.energy_lost;
    for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 3; ++col) sums_.collisional[3 * row + col] += dr[row] * out.delta_v_i[col];
    ++a.collisions;
    ++b.collisions;
    ++counters_.collisions;
    predict_with<Search>(i);
    predict_with<Search>(j);
}

void Simulation::cross(int i, int face) {
    advance(i);
    Particle& p = particles_[i];
    const int n = boundary_.cells;
    const double L = boundary_.box_length;
    std::array<int, 3> index = coordinates_of(p.cell);
    const int axis = face / 2;
    const int step = face % 2 == 1 ? 1 : -1;
    index[axis] += step;
    if (axis == 1 && boundary_.sheared() && (index[1] == n || index[1] == -1)) {
        const int side = step;
        const double offset = boundary_.reenter(p.position, p.velocity, side, now_);
        images_[i][1] += side;
        // The offset used is γ̇Lt less whole boxes; count those in image x, so that position +
        // image · edges (edges row (γ̇Lt, L, 0)) stays the continuous trajectory.
        images_[i][0] -= side * static_cast<std::int32_t>(std::llround((unwrapped_offset(time()) - offset) / L));
        while (p.position.x >= L) { p.position.x -= L; ++images_[i][0]; }
        while (p.position.x < 0.0) { p.position.x += L; --images_[i][0]; }
        index[0] = std::clamp(static_cast<int>(std::floor(p.position.x / boundary_.cell_width)), 0, n - 1);
        index[1] = side > 0 ? 0 : n - 1;
    } else if (index[axis] == n) {
        index[axis] = 0;
        p.position[axis] -= L;
        ++images_[i][axis];
    } else if (index[axis] == -1) {
        index[axis] = n - 1;
        p.position[axis] += L;
        --images_[i][axis];
    }
    remove_from_cell(i);
    insert_in_cell(i, (index[2] * n + index[1]) * n + index[0], CellScan::cells_grow);
    ++counters_.crossings;
    predict_with<CellScan>(i);
}

// Time until sphere i is δ/2 from its shell centre: the positive root of |dr + v t|² = (δ/2)²,
// dr = r − c inside the shell, taken in the form without cancellation. Round-off that has carried
// the sphere to or past the shell (c >= 0) gives 0: the list is rebuilt at once.
double Simulation::shell_exit_time(int i) const {
    const Particle& p = particles_[i];
    const Vec3 dr = p.position - centre_[i];
    const double a = dot(p.velocity, p.velocity);
    if (!(a > 0.0)) return never;
    const double b = dot(dr, p.velocity);
    const double c = dot(dr, dr) - 0.25 * shell_ * shell_;
    if (c >= 0.0) return 0.0;
    const double root = std::sqrt(b * b - a * c);
    return b >= 0.0 ? -c / (b + root) : (root - b) / a;
}

// Every listed neighbour against particle i (at now), with the image each entry names.
void Simulation::evaluate_list(int i, Vec3 ri, Vec3 vi, Candidates& found) const {
    const std::int32_t* entries = &list_[static_cast<std::size_t>(i) * list_capacity_];
    const int count = list_count_[i];
    for (int k = 0; k < count; ++k) __builtin_prefetch(&particles_[entries[k] >> 5]);
    auto separation = [&](int k, Vec3& dr, Vec3& dv) {
        dr = position_of(entries[k] >> 5, now_) - ri;
        dr += list_shift_[entries[k] & 31];
        dv = particles_[entries[k] >> 5].velocity - vi;
    };
    offer_nearest<16>(count, separation, [&](int k) { return entries[k] >> 5; }, found);
}

// shift_boundary (sheared_boundary.cpp) scans the newly facing column with the sheared evaluation.
template void Simulation::evaluate_gathered<true>(int i, Vec3 ri, Vec3 vi, Candidates& found) const;

// The predictions the cold parts (neighbour_lists.cpp, sheared_boundary.cpp) call for their own search.
template void Simulation::predict_with<Simulation::CellScan>(int);
template void Simulation::predict_with<Simulation::ShellLists>(int);

}  // namespace edmd
