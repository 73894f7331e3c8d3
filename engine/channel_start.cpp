// The channel's start, cut from a periodic packing (channel.hpp, cut_channel).
#include "channel.hpp"

namespace edmd {

ChannelStart cut_channel(const std::vector<Vec3>& positions, const std::vector<Vec3>& velocities, double box_length,
                         bool rough, double gravity) {
    ChannelStart out;
    out.scene.length = box_length;
    out.scene.width = box_length;
    out.scene.gravity = gravity;
    // The box's spheres do not overlap across its periodic y faces either, so the beads (y < 1)
    // and the free spheres (1 <= y <= L − ½) of one packing are clear of each other; with a smooth
    // plate the free spheres start at y = ½, where the plate's contact plane is.
    const double lowest_free = rough ? 1.0 : 0.5, highest_free = box_length - 0.5;
    for (std::size_t i = 0; i < positions.size(); ++i) {
        const Vec3 r = positions[i];
        if (r.y < lowest_free) {
            if (rough) out.scene.beads.push_back(r);
        } else if (r.y <= highest_free) {
            out.positions.push_back(r);
            out.velocities.push_back(velocities[i]);
            out.kept.push_back(static_cast<int>(i));
        }
    }
    return out;
}

}  // namespace edmd
