// Neighbour lists (at rest, neighbour_shell > 0; simulation.hpp): building a sphere's list from
// the cells, taking it off its neighbours' lists, and the rebuild at a shell exit with the offers
// of new pairs it owes the spheres it lists.
#include "kernels.hpp"
#include "simulation_internal.hpp"

namespace edmd {

using namespace simulation_internal;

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
        insert_in_cell(i, cell, ShellLists::cells_grow);
    }
    link_neighbours(i, false);
    predict_with<ShellLists>(i);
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
        predict_with<ShellLists>(j);
    } else if (plan.backup_partner < 0 || now_ + t < plan.backup_time) {
        plan.backup_partner = -1;
        plan.complete = false;
    }
}

}  // namespace edmd
