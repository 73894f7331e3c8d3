#include "simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <sstream>
#include <type_traits>

#include "kernels.hpp"

namespace edmd {

namespace {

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

int floor_div(int a, int n) { return a >= 0 ? a / n : -((-a + n - 1) / n); }

// Gives every block of `blocks` (fixed-capacity arrays, counts[k] entries used in block k) four
// more slots, in place: blocks move up from the last to the first, so none is overwritten before
// it has moved and no second copy is made. The new slots hold `fill`. Returns the new capacity.
int widen_blocks(LargeArray<std::int32_t>& blocks, const LargeArray<std::int32_t>& counts, int capacity,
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

}  // namespace

std::string rapid_collisions_message(int sphere, int count, double interval, const std::string& when,
                                     double restitution) {
    std::ostringstream os;
    os << "sphere " << sphere << " collided " << count << " times in a row, each within " << interval
       << " of the last, at t = " << when;
    if (restitution < 1.0)
        os << ": inelastic collapse (restitution " << restitution
           << "); raise [dynamics] restitution or turn on the TC model with [dynamics] tc_time > 0";
    else
        os << " with elastic collisions, which is not inelastic collapse: the time between collisions has fallen "
              "to the clock's resolution (is [dynamics] shear_rate or [system] temperature too large, or the run so "
              "long that shear heating made the spheres this fast?)";
    return os.str();
}

namespace {

std::string describe_time(double t) {
    std::ostringstream os;
    os.precision(10);
    os << t;
    return os.str();
}

}  // namespace

Simulation::Simulation(const Dynamics& dynamics, std::vector<Vec3> positions, std::vector<Vec3> velocities)
    : dynamics_(dynamics) {
    if (positions.size() != velocities.size() || positions.size() < 2)
        throw std::invalid_argument("Simulation: need as many velocities as positions, and two spheres at least");
    const double L = dynamics_.box_length;
    if (!(L >= 3.0))
        throw std::invalid_argument("Simulation: the box edge must be at least 3 d for the cell list");
    half_box_ = 0.5 * L;
    boundary_.box_length = L;
    boundary_.shear_rate = dynamics_.shear_rate;
    const double shell = dynamics_.neighbour_shell;
    if (!(shell >= 0.0 && shell <= 0.9))
        throw std::invalid_argument("Simulation: the neighbour shell must be in [0, 0.9] d");
    // Lists need cells of at least 1 + δ and three of them along each edge; otherwise cells.
    // List entries pack the index with 5 bits of image code: at most 2^26 spheres.
    lists_ = shell > 0.0 && !boundary_.sheared() && std::floor(L / (1.0 + shell)) >= 3.0 &&
             positions.size() < (std::size_t{1} << 26);
    shell_ = lists_ ? shell : 0.0;
    boundary_.cells = static_cast<int>(std::floor(L / (1.0 + shell_)));
    boundary_.cell_width = L / boundary_.cells;
    const int count = static_cast<int>(positions.size());
    particles_.resize(count);
    images_.assign(count, {0, 0, 0});
    affine_free_x_.assign(count, 0.0);
    for (int i = 0; i < count; ++i) {
        Vec3 r = positions[i];
        for (int axis = 0; axis < 3; ++axis) {
            const double wraps = std::floor(r[axis] / L);
            r[axis] -= wraps * L;
            images_[i][axis] = static_cast<std::int32_t>(wraps);
        }
        particles_[i].position = r;
        particles_[i].velocity = velocities[i];
    }
    events_.assign(count, Event{});
    plans_.assign(count, Plan{});
    last_collision_.assign(count, -std::numeric_limits<double>::infinity());
    rapid_collisions_.assign(count, 0);
    identity_.resize(count);
    index_of_.resize(count);
    for (int i = 0; i < count; ++i) identity_[i] = index_of_[i] = i;
    positions = {};  // the state lives in particles_ now: free the inputs before the first renumbering
    velocities = {};
    build_cells();
    if (lists_) {
        for (int code = 0; code < 27; ++code)
            list_shift_[code] = {(code % 3 - 1) * L, (code / 3 % 3 - 1) * L, (code / 9 - 1) * L};
        centre_.resize(count);
        for (int i = 0; i < count; ++i) centre_[i] = particles_[i].position;
        list_capacity_ = 16;
        list_.assign(static_cast<std::size_t>(count) * list_capacity_, 0);
        list_count_.assign(count, 0);
        mark_.assign(count, 0);
        for (int i = 0; i < count; ++i) link_neighbours(i, true);
    }
    reorder(false);
    calendar_.reset(count, 1.0, now_);
    for (int i = 0; i < count; ++i) predict(i);
    retune_calendar();
}

void Simulation::build_cells() {
    const int n = boundary_.cells;
    const double w = boundary_.cell_width;
    int next = 0;
    for (int dy = -1; dy <= 1; ++dy)  // the same order as predict_near_boundary's loops
        for (int dz = -1; dz <= 1; ++dz)
            for (int dx = -1; dx <= 1; ++dx) stencil_offsets_[next++] = (dz * n + dy) * n + dx;
    const std::size_t cells = static_cast<std::size_t>(n) * n * n;
    // Unit spheres centred in a cube of side w lie inside the cube of side w + 1; no packing beats
    // Kepler's density π/√18, so at most π/√18 (w + 1)³ / (π/6) centres fit in one cell. Cells of
    // shell centres (neighbour lists) can hold more, as centres come as close as 1 − δ: they grow
    // when one fills (insert_in_cell).
    const double kepler = std::numbers::pi / std::sqrt(18.0);
    cell_capacity_ = static_cast<int>(kepler * std::pow(w + 1.0, 3) / (std::numbers::pi / 6.0)) + 1;
    cell_capacity_ = (cell_capacity_ + 3) / 4 * 4;  // whole 16-byte blocks, copied without a library call
    // Cells of centres are read by their counts, never copied whole: start them small (about four
    // times their mean filling) and let them grow.
    if (lists_) cell_capacity_ = std::min(cell_capacity_, 8);
    cell_count_.assign(cells, 0);
    cell_slots_.assign(cells * static_cast<std::size_t>(cell_capacity_), -1);
    slot_in_cell_.assign(particles_.size(), -1);
    gathered_.assign(static_cast<std::size_t>(31 * cell_capacity_), 0);
    gathered_shift_.assign(gathered_.size(), 0);
    for (int i = 0; i < size(); ++i) {
        int index[3];
        for (int axis = 0; axis < 3; ++axis)
            index[axis] = std::clamp(static_cast<int>(std::floor(particles_[i].position[axis] / w)), 0, n - 1);
        insert_in_cell(i, (index[2] * n + index[1]) * n + index[0]);
    }
}

void Simulation::insert_in_cell(int i, int cell) {
    int& count = cell_count_[cell];
    if (count == cell_capacity_ && lists_) cell_capacity_ = widen_blocks(cell_slots_, cell_count_, cell_capacity_, -1);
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

// Renumbers the particles in cell order, so that a scan reads neighbours that sit close together in
// memory. Every index held anywhere is remapped; the pending event times move with their particles.
// The cadence is fixed by the event count, and ids never change, so results stay deterministic.
void Simulation::reorder(bool reschedule) {
    const double shift = reschedule ? rebase_time() : 0.0;
    const int count = size();
    std::vector<int> order;  // new index -> old index
    order.reserve(count);
    for (std::size_t cell = 0; cell < cell_count_.size(); ++cell)
        for (int slot = 0; slot < cell_count_[cell]; ++slot) order.push_back(cell_slots_[cell * cell_capacity_ + slot]);
    std::vector<int> new_index(count);
    for (int k = 0; k < count; ++k) new_index[order[k]] = k;
    // In place, cycle by cycle (new k <- old order[k]), so renumbering needs no second copy of
    // the state: the peak memory stays that of the state itself.
    std::vector<char> placed(count);
    auto permute_blocks = [&](auto& values, std::size_t block) {
        using T = typename std::decay_t<decltype(values)>::value_type;
        std::fill(placed.begin(), placed.end(), 0);
        std::vector<T> held(block);
        for (int start = 0; start < count; ++start) {
            if (placed[start]) continue;
            std::copy_n(&values[start * block], block, held.begin());
            int k = start;
            while (order[k] != start) {
                std::copy_n(&values[order[k] * block], block, &values[k * block]);
                placed[k] = 1;
                k = order[k];
            }
            std::copy_n(held.begin(), block, &values[k * block]);
            placed[k] = 1;
        }
    };
    auto permute = [&](auto& values) { permute_blocks(values, 1); };
    std::vector<double> times(count, never);
    if (reschedule)
        for (int k = 0; k < count; ++k) times[k] = calendar_.time_of(order[k]) - shift;
    permute(particles_);
    permute(events_);
    permute(plans_);
    permute(images_);
    permute(affine_free_x_);
    permute(last_collision_);
    permute(rapid_collisions_);
    permute(slot_in_cell_);
    permute(identity_);
    for (int k = 0; k < count; ++k) {
        index_of_[identity_[k]] = k;
        if (events_[k].partner >= 0) events_[k].partner = new_index[events_[k].partner];
        if (plans_[k].backup_partner >= 0) plans_[k].backup_partner = new_index[plans_[k].backup_partner];
    }
    if (lists_) {
        permute(centre_);
        permute(list_count_);
        const std::size_t stride = static_cast<std::size_t>(list_capacity_);
        permute_blocks(list_, stride);
        for (int k = 0; k < count; ++k)
            for (int m = 0; m < list_count_[k]; ++m) {
                std::int32_t& e = list_[k * stride + m];
                e = (new_index[e >> 5] << 5) | (e & 31);
            }
    }
    for (std::size_t cell = 0; cell < cell_count_.size(); ++cell)
        for (int slot = 0; slot < cell_count_[cell]; ++slot) {
            auto& entry = cell_slots_[cell * cell_capacity_ + slot];
            entry = new_index[entry];
        }
    if (reschedule) {
        calendar_.reset(count, calendar_.bucket_width(), now_);
        for (int k = 0; k < count; ++k) calendar_.schedule(k, times[k]);
    }
    next_reorder_ = counters_.events + 50 * static_cast<std::int64_t>(count);
}

// Moves the time origin to the present: every particle is advanced to now (its flight integrals
// added), and every clock is shifted by −now. Subtracting now from a time within a factor of two
// of it is exact (Sterbenz), so pending events keep their order; the calendar is then refilled by
// the caller (reorder), which reschedules every event shifted by the returned amount.
double Simulation::rebase_time() {
    const double shift = now_;
    for (int i = 0; i < size(); ++i) {
        advance(i);
        particles_[i].time = 0.0;
        plans_[i].crossing_time -= shift;
        plans_[i].backup_time -= shift;
        last_collision_[i] -= shift;
    }
    boundary_.epoch_time -= shift;
    time_origin_ += shift;
    now_ = 0.0;
    return shift;
}

void Simulation::retune_calendar() {
    // Each particle holds one event; their mean distance ahead sets the event density in time.
    double ahead = 0.0;
    int finite = 0;
    for (int i = 0; i < size(); ++i) {
        const double t = calendar_.time_of(i);
        if (std::isfinite(t)) {
            ahead += t - now_;
            ++finite;
        }
    }
    double width = finite > 0 ? events_per_bucket * ahead / (static_cast<double>(finite) * finite) : 1.0;
    if (!(width > 0.0)) width = 1e-6;
    calendar_.retune(width, now_);
    next_retune_ = counters_.events + 10 * static_cast<std::int64_t>(size());
}

// Along a flight Δu_x = a + b s (s = time since t0): a = v_x − γ̇ (y(t0) − L/2), b = −γ̇ v_y.
std::pair<double, double> Simulation::fluctuating_x_line(const Particle& p, double t0) const {
    const double y0 = p.position.y + (t0 - p.time) * p.velocity.y;
    return {p.velocity.x - dynamics_.shear_rate * (y0 - half_box_), -dynamics_.shear_rate * p.velocity.y};
}

double Simulation::add_kinetic_integral(const Particle& p, double t0, double t1, std::array<double, 6>& sum) const {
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

// ∫ Δu_x dt over a flight from t0 to t1: the affine-free displacement in x (DESIGN.md).
double Simulation::fluctuating_x_integral(const Particle& p, double t0, double t1) const {
    const double dt = t1 - t0;
    if (dt <= 0.0) return 0.0;
    const auto [a, b] = fluctuating_x_line(p, t0);
    return a * dt + 0.5 * b * dt * dt;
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

void Simulation::predict(int i) {
    ++counters_.scans;
    const Particle& p = particles_[i];  // already advanced to now_
    int face = -1;
    double crossing;  // the next change of neighbourhood: a cell crossing, or the shell exit
    Candidates found{never, never};
    if (lists_) {
        crossing = shell_exit_time(i);
        face = shell_exit_face;
        found = Candidates{crossing, crossing};  // a collision after the exit need not be known yet
        evaluate_list(i, p.position, p.velocity, found);
    } else {
        const int n = boundary_.cells;
        const std::array<int, 3> index = coordinates_of(p.cell);
        const auto [cx, cy, cz] = index;
        crossing = crossing_time(i, index, face);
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
    }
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

double Simulation::next_event_time() {
    const int i = calendar_.top();
    const double t = i >= 0 ? calendar_.time_of(i) : never;
    return time_origin_ + std::min(t, boundary_.next_epoch_time());
}

// Prefetching: in a system larger than the cache every event starts with misses on records
// nobody could know in advance, unless the events to come are read ahead. An event's reads form
// chains three deep: the sphere's records (particle, event, plan, list); the listed neighbours and
// the partner's records; the partner's neighbours. So each step asks for the first link of the
// events due soon (the heap root's two children, one item of the next bucket), the second of the
// likely next event, and the third of this event. No result depends on it.
void Simulation::prefetch_records(int i) const {
    __builtin_prefetch(&particles_[i]);
    __builtin_prefetch(&events_[i]);
    __builtin_prefetch(&plans_[i]);
    __builtin_prefetch(&affine_free_x_[i]);
    calendar_.prefetch(i);
    if (lists_) {
        __builtin_prefetch(&centre_[i]);
        __builtin_prefetch(&list_count_[i]);
        const std::int32_t* entries = &list_[static_cast<std::size_t>(i) * list_capacity_];
        __builtin_prefetch(entries);
        __builtin_prefetch(entries + list_capacity_ - 1);
    }
}

void Simulation::prefetch_neighbours(int i) const {
    if (!lists_) return;
    const std::int32_t* entries = &list_[static_cast<std::size_t>(i) * list_capacity_];
    const int count = list_count_[i];
    for (int k = 0; k < count; ++k) __builtin_prefetch(&particles_[entries[k] >> 5]);
}

void Simulation::prefetch_ahead(int i) {
    calendar_.visit_upcoming([this](int item) { prefetch_records(item); });
    if (const int next = calendar_.likely_next(); next >= 0) {
        prefetch_neighbours(next);
        if (events_[next].partner >= 0) prefetch_records(events_[next].partner);
        if (plans_[next].backup_partner >= 0) __builtin_prefetch(&particles_[plans_[next].backup_partner]);
    }
    if (events_[i].partner >= 0) prefetch_neighbours(events_[i].partner);
}

StepResult Simulation::step() {
    if (counters_.events >= next_reorder_) reorder(true);
    if (counters_.events >= next_retune_) retune_calendar();
    const int i = calendar_.top();
    if (size() >= dynamics_.read_ahead_from && i >= 0) prefetch_ahead(i);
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
                predict(i);
            }
            return {EventKind::stale, time(), identity_[i]};
        }
        collide(i, j);
        return {EventKind::collision, time(), identity_[i], identity_[j]};
    }
    if (lists_) {
        rebuild(i);
        return {EventKind::shell_exit, time(), identity_[i]};
    }
    cross(i, -1 - event.partner);
    return {EventKind::cell_crossing, time(), identity_[i]};
}

void Simulation::run_collisions(std::int64_t count) {
    const std::int64_t target = counters_.collisions + count;
    while (counters_.collisions < target) step();
}

void Simulation::collide(int i, int j) {
    advance(i);
    advance(j);
    Particle& a = particles_[i];
    Particle& b = particles_[j];
    const double L = boundary_.box_length;
    // The nearest image of j: at contact it is 1 d away and every other image at least L - 1 > 2.
    Vec3 dr = a.position - b.position;
    Vec3 g = a.velocity - b.velocity;
    const double s = std::nearbyint(dr.y / L);
    dr.y -= s * L;
    if (boundary_.sheared()) {
        dr.x -= s * boundary_.offset(now_);
        g.x -= s * boundary_.image_speed();
    }
    dr.x -= L * std::nearbyint(dr.x / L);
    dr.z -= L * std::nearbyint(dr.z / L);

    const double distance2 = dot(dr, dr);
    if (distance2 < 1.0) {
        const double overlap = 1.0 - std::sqrt(distance2);
        counters_.max_overlap = std::max(counters_.max_overlap, overlap);
        if (overlap > overlap_noise) ++counters_.overlaps;
        if (overlap > dynamics_.overlap_tolerance) {
            std::ostringstream os;
            os << "spheres " << identity_[i] << " and " << identity_[j] << " overlap by " << overlap << " d at t = " << describe_time(now_)
               << ", beyond [run] overlap_tolerance = " << dynamics_.overlap_tolerance;
            throw SimulationError(os.str());
        }
    }
    double restitution = dynamics_.restitution;
    if (dynamics_.tc_time > 0.0 &&
        (now_ - last_collision_[i] < dynamics_.tc_time || now_ - last_collision_[j] < dynamics_.tc_time))
        restitution = 1.0;  // TC model (Luding & McNamara 1998): no dissipation within tc_time
    // Counted for grazing contacts too: should round-off keep a touching pair "approaching" in the
    // prediction but "separating" here, time would stop; the count ends that with an error.
    for (const int k : {i, j}) {
        rapid_collisions_[k] = now_ - last_collision_[k] < collapse_interval ? rapid_collisions_[k] + 1 : 0;
        last_collision_[k] = now_;
        if (rapid_collisions_[k] >= collapse_count) {
            throw SimulationError(rapid_collisions_message(identity_[k], collapse_count, collapse_interval,
                                                           describe_time(now_), dynamics_.restitution));
        }
    }
    if (dot(dr, g) >= 0.0) {
        // Round-off turned a grazing approach into separation: nothing to resolve.
        ++counters_.stale;
        predict(i);
        predict(j);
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
    predict(i);
    predict(j);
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
        // Lees–Edwards re-entry: y -= ±L, x -= ±Δ(t), v_x -= ±γ̇L (Δu is unchanged).
        const int side = step;
        const double offset = boundary_.offset(now_);
        p.position.y -= side * L;
        p.position.x -= side * offset;
        p.velocity.x -= side * boundary_.image_speed();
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
    insert_in_cell(i, (index[2] * n + index[1]) * n + index[0]);
    ++counters_.crossings;
    predict(i);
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

void Simulation::add_to_list(int i, int j, int shift_code) {
    if (list_count_[i] == list_capacity_) list_capacity_ = widen_blocks(list_, list_count_, list_capacity_, 0);
    list_[static_cast<std::size_t>(i) * list_capacity_ + list_count_[i]++] = (j << 5) | shift_code;
}

// Lists i and every sphere whose centre is within 1 + δ of i's, both ways (greater_only: only
// spheres of higher index, for the first build). The cells hold centres and are 1 + δ wide, so
// these lie in the 27 cells around i's; a cell across a box face is read through its image, the
// same for all its spheres (n >= 3 cells: no cell is reached through two images).
void Simulation::link_neighbours(int i, bool greater_only) {
    const int n = boundary_.cells;
    const double reach2 = (1.0 + shell_) * (1.0 + shell_);
    const Particle& p = particles_[i];
    const Vec3 c = centre_[i];
    const auto [cx, cy, cz] = coordinates_of(p.cell);
    const bool inner = cx > 0 && cx < n - 1 && cy > 0 && cy < n - 1 && cz > 0 && cz < n - 1;
    for (int s = 0; s < 27; ++s) {
        int cell = p.cell + stencil_offsets_[s];
        int code = 13;  // no image shift
        if (!inner) {
            // stencil_offsets_ runs dy outermost, then dz, then dx (see build_cells).
            const int step[3] = {s % 3 - 1, s / 9 - 1, s / 3 % 3 - 1};  // dx, dy, dz
            const int at[3] = {cx, cy, cz};
            int index[3], shift[3];
            for (int axis = 0; axis < 3; ++axis) {
                index[axis] = at[axis] + step[axis];
                shift[axis] = index[axis] < 0 ? -1 : (index[axis] >= n ? 1 : 0);
                index[axis] -= shift[axis] * n;
            }
            cell = (index[2] * n + index[1]) * n + index[0];
            // A cell past the upper face holds centres near 0: its image is one box up (+L).
            code = 9 * (shift[2] + 1) + 3 * (shift[1] + 1) + (shift[0] + 1);
        }
        const Vec3 image = list_shift_[code];
        const std::int32_t* slots = &cell_slots_[static_cast<std::size_t>(cell) * cell_capacity_];
        for (int slot = 0; slot < cell_count_[cell]; ++slot) {
            const int j = slots[slot];
            if (j == i || (greater_only && j < i)) continue;
            const Vec3 d = centre_[j] + image - c;
            if (dot(d, d) >= reach2) continue;
            add_to_list(i, j, code);
            add_to_list(j, i, 26 - code);  // the opposite image
        }
    }
}

// Takes i off its neighbours' lists and empties its own; the old neighbours are marked.
void Simulation::unlink_neighbours(int i) {
    const std::size_t stride = static_cast<std::size_t>(list_capacity_);
    for (int k = 0; k < list_count_[i]; ++k) {
        const int j = list_[i * stride + k] >> 5;
        mark_[j] = stamp_;
        std::int32_t* entries = &list_[j * stride];
        for (int m = 0; m < list_count_[j]; ++m)
            if ((entries[m] >> 5) == i) {
                entries[m] = entries[--list_count_[j]];
                break;
            }
    }
    list_count_[i] = 0;
}

// Shell exit: i's position becomes its centre (wrapped into the box), its list is made anew, its
// next event predicted, and every sphere new to its list is offered the pair (i, j), which that
// sphere's own prediction did not know.
void Simulation::rebuild(int i) {
    ++counters_.shell_exits;
    advance(i);
    Particle& p = particles_[i];
    const double L = boundary_.box_length;
    for (int axis = 0; axis < 3; ++axis) {
        if (p.position[axis] >= L) {
            p.position[axis] -= L;
            ++images_[i][axis];
        } else if (p.position[axis] < 0.0) {
            p.position[axis] += L;
            --images_[i][axis];
            if (p.position[axis] >= L) {  // rounded up to L itself
                p.position[axis] -= L;
                ++images_[i][axis];
            }
        }
    }
    if (++stamp_ == 0) {  // the stamps wrapped: clear the marks
        std::fill(mark_.begin(), mark_.end(), 0u);
        stamp_ = 1;
    }
    unlink_neighbours(i);
    centre_[i] = p.position;
    const int n = boundary_.cells;
    const double w = boundary_.cell_width;
    int index[3];
    for (int axis = 0; axis < 3; ++axis) index[axis] = std::clamp(static_cast<int>(std::floor(p.position[axis] / w)), 0, n - 1);
    const int cell = (index[2] * n + index[1]) * n + index[0];
    if (cell != p.cell) {
        remove_from_cell(i);
        insert_in_cell(i, cell);
    }
    link_neighbours(i, false);
    predict(i);
    const std::size_t stride = static_cast<std::size_t>(list_capacity_);
    for (int k = 0; k < list_count_[i]; ++k) {
        const int j = list_[i * stride + k] >> 5;
        if (mark_[j] != stamp_) offer_new_partner(j, i, 26 - (list_[i * stride + k] & 31));  // j sees i's opposite image
    }
}

// Sphere j has just been listed with i: if the pair meets before j's scheduled event (a tie too:
// that event may turn stale), j is predicted anew; if it meets before j's runner-up, the runner-up
// and what came after it are no longer known to be next.
void Simulation::offer_new_partner(int j, int i, int code) {
    Plan& plan = plans_[j];
    const double horizon = plan.crossing_time - now_;
    const Vec3 dr = particles_[i].position + list_shift_[code] - position_of(j, now_);
    const double t = predict_collision(dr, particles_[i].velocity - particles_[j].velocity, horizon);
    if (!(t < horizon)) return;
    if (now_ + t <= calendar_.time_of(j)) {
        advance(j);
        predict(j);
    } else if (plan.backup_partner < 0 || now_ + t < plan.backup_time) {
        plan.backup_partner = -1;
        plan.complete = false;
    }
}

void Simulation::shift_boundary() {
    boundary_.epoch_time = boundary_.next_epoch_time();
    ++boundary_.epoch;
    ++counters_.shifts;
    const int n = boundary_.cells;
    const int k = boundary_.column_shift();
    // One new column of cells comes within reach of each row facing the boundary. A partner found
    // there before the scheduled event calls for a full new prediction (rare: the column is at
    // least a cell width away); one found later only makes the plan incomplete.
    for (const int side : {+1, -1}) {
        const int row = side > 0 ? n - 1 : 0;
        for (int cz = 0; cz < n; ++cz) {
            for (int cx = 0; cx < n; ++cx) {
                const int new_column = side > 0 ? cx - k - 2 : cx + k + 2;
                const int cell = (cz * n + row) * n + cx;
                for (int slot = 0; slot < cell_count_[cell]; ++slot) {
                    const int i = cell_slots_[static_cast<std::size_t>(cell) * cell_capacity_ + slot];
                    Plan& plan = plans_[i];
                    const double horizon = plan.crossing_time - now_;
                    Candidates found{horizon, horizon};
                    gathered_count_ = 0;
                    shift_count_ = 0;
                    gather_sheared_columns(cz, new_column, 1, side);
                    evaluate_gathered<true>(i, position_of(i, now_), particles_[i].velocity, found);
                    if (found.first_partner >= 0) {
                        if (now_ + found.first <= calendar_.time_of(i)) {  // a tie too: the event may turn stale
                            advance(i);
                            predict(i);
                        } else if (plan.backup_partner < 0 || now_ + found.first < plan.backup_time) {
                            plan.backup_partner = -1;
                            plan.complete = false;
                        }
                    }
                }
            }
        }
    }
}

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

Vec3 Simulation::position_of(int i, double t) const {
    const Particle& p = particles_[i];
    return p.position + (t - p.time) * p.velocity;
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
        u.x -= dynamics_.shear_rate * (r.y - half_box_);
        for (int a = 0; a < 3; ++a) {
            velocity[a][id] = static_cast<float>(u[a]);
            displacement[a][id] = static_cast<float>(d[a] - reference[id][a]);
        }
    }
}

Vec3 Simulation::fluctuating_velocity_at(int id, double t) const {
    Vec3 u = velocity(id);
    u.x -= dynamics_.shear_rate * (position_at(id, t).y - half_box_);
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

double Simulation::deepest_overlap_at(double t) const {
    const double L = boundary_.box_length;
    const double offset = this->offset(t);
    double deepest = 0.0;
    for (int i = 0; i < size(); ++i) {
        const Vec3 ri = position_at(i, t);
        for (int j = i + 1; j < size(); ++j) {
            Vec3 dr = ri - position_at(j, t);
            const double s = std::nearbyint(dr.y / L);
            dr.y -= s * L;
            dr.x -= s * offset;
            dr.x -= L * std::nearbyint(dr.x / L);
            dr.z -= L * std::nearbyint(dr.z / L);
            const double distance2 = dot(dr, dr);
            if (distance2 < 1.0) deepest = std::max(deepest, 1.0 - std::sqrt(distance2));
        }
    }
    return deepest;
}

// The fields of the dynamical state in one fixed order, for writing and for reading back alike.
template <typename Archive, typename Self>
void Simulation::transfer(Archive& archive, Self& s) {
    archive.io(s.dynamics_);
    archive.io(s.boundary_.epoch);
    archive.io(s.boundary_.epoch_time);
    archive.io(s.time_origin_);
    archive.io(s.particles_);
    archive.io(s.events_);
    archive.io(s.plans_);
    archive.io(s.images_);
    archive.io(s.affine_free_x_);
    archive.io(s.identity_);
    archive.io(s.index_of_);
    archive.io(s.last_collision_);
    archive.io(s.rapid_collisions_);
    archive.io(s.cell_count_);
    archive.io(s.cell_capacity_);  // cells of centres grow while a run goes on
    archive.io(s.cell_slots_);
    archive.io(s.slot_in_cell_);
    archive.io(s.centre_);
    archive.io(s.list_capacity_);
    archive.io(s.list_);
    archive.io(s.list_count_);
    archive.io(s.counters_);
    archive.io(s.sums_);
    archive.io(s.now_);
    archive.io(s.next_retune_);
    archive.io(s.next_reorder_);
}

void Simulation::save(StateWriter& out) const {
    transfer(out, *this);
    std::vector<double> times(particles_.size());
    for (int i = 0; i < size(); ++i) times[i] = calendar_.time_of(i);
    out.put(times);
    out.put(calendar_.bucket_width());
}

void Simulation::restore(StateReader& in) {
    const std::size_t count = particles_.size(), cells = cell_count_.size();
    const bool lists = lists_;
    transfer(in, *this);
    std::vector<double> times;
    in.get(times);
    double width = 0.0;
    in.get(width);
    const std::size_t capacity = static_cast<std::size_t>(cell_capacity_);
    const bool lists_match = lists ? centre_.size() == count && list_count_.size() == count &&
                                         list_.size() == count * static_cast<std::size_t>(list_capacity_)
                                   : centre_.empty() && list_.empty();
    if (particles_.size() != count || times.size() != count || cell_count_.size() != cells ||
        cell_slots_.size() != cells * capacity || !lists_match || !(width > 0.0))
        throw CheckpointError("checkpoint: the saved system does not match the config's");
    gathered_.assign(31 * capacity, 0);
    gathered_shift_.assign(gathered_.size(), 0);
    // The calendar is rebuilt from the pending times: its order depends on (time, index) only.
    calendar_.reset(static_cast<int>(count), width, now_);
    for (std::size_t i = 0; i < count; ++i) calendar_.schedule(static_cast<int>(i), times[i]);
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
