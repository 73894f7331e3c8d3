// The Lees–Edwards boundary's shift event (lees_edwards.hpp): when the offset has moved by a cell
// width, one new column of cells faces each boundary row, and its spheres are offered to those of
// the row.
#include "kernels.hpp"
#include "simulation_internal.hpp"

namespace edmd {

using namespace simulation_internal;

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
                            predict_with<CellScan>(i);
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

}  // namespace edmd
