// The Simulation's whole dynamical state, written to and read back from a checkpoint.
#include "kernels.hpp"
#include "simulation_internal.hpp"

namespace edmd {

using namespace simulation_internal;

// The fields of the dynamical state in one fixed order, for writing and for reading back alike.
template <typename Archive, typename Self>
void Simulation::transfer(Archive& archive, Self& s) {
    archive.io(s.rule_);
    archive.io(s.boundary_.box_length);
    archive.io(s.boundary_.shear_rate);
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

}  // namespace edmd
