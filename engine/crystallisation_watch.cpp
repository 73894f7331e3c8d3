#include "crystallisation_watch.hpp"

#include "solid_order.hpp"

namespace edmd {

double solid_fraction_of(const std::vector<Vec3>& positions, double box_length, double offset) {
    std::vector<double> xyz;
    xyz.reserve(3 * positions.size());
    for (const Vec3& r : positions) xyz.insert(xyz.end(), {r.x, r.y, r.z});
    return common::solid_fraction(xyz, {box_length, offset});
}

double solid_fraction_at(const Simulation& sim, double box_length, double t) {
    std::vector<Vec3> positions(sim.size());
    std::array<std::int32_t, 3> image{};
    for (int id = 0; id < sim.size(); ++id) sim.wrapped_position_at(id, t, positions[id], image);
    return solid_fraction_of(positions, box_length, sim.offset(t));
}

double record_solid_fraction(std::vector<SolidFractionRecord>& series, double t, std::int64_t collisions,
                             const std::function<double()>& measure) {
    if (!series.empty() && series.back().time == t && series.back().collisions == collisions)
        return series.back().value;
    series.push_back({t, collisions, measure()});
    return series.back().value;
}

}  // namespace edmd
