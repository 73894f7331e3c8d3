// The Simulation's set-up and memory layout: the constructor, the cells, the renumbering of the
// spheres in cell order, the moves of the time origin and the calendar's tuning; and the message
// of a run stopped by rapid collisions.
#include "kernels.hpp"
#include "simulation_internal.hpp"

namespace edmd {

using namespace simulation_internal;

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

Simulation::Simulation(const Dynamics& dynamics, std::vector<Vec3> positions, std::vector<Vec3> velocities)
    : rule_(dynamics) {
    if (positions.size() != velocities.size() || positions.size() < 2)
        throw std::invalid_argument("Simulation: need as many velocities as positions, and two spheres at least");
    const double L = dynamics.box_length;
    if (!(L >= 3.0))
        throw std::invalid_argument("Simulation: the box edge must be at least 3 d for the cell list");
    half_box_ = 0.5 * L;
    boundary_.box_length = L;
    boundary_.shear_rate = dynamics.shear_rate;
    const double shell = rule_.neighbour_shell;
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
        insert_in_cell(i, (index[2] * n + index[1]) * n + index[0], lists_);
    }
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

}  // namespace edmd
