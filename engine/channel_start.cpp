// The channel's start, cut from a periodic packing (channel.hpp, cut_channel).
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <cmath>
#include <memory>

#include "channel.hpp"

namespace edmd {

namespace {

// A random monolayer of beads resting on the plate (centres at y = ½), x and z periodic with edge
// L: random sequential addition of unit discs until 100 L² tries in a row find no room, then every
// point of a 0.05 d grid, in a random order, that still has room: the layer is saturated (no room
// for another disc, the jamming coverage 0.547 of Feder 1980 up to the grid), so no hole lets a
// free sphere through to the plate.
std::vector<Vec3> random_monolayer(double L, unsigned long seed) {
    const std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)> rng(gsl_rng_alloc(gsl_rng_mt19937), gsl_rng_free);
    gsl_rng_set(rng.get(), seed);
    const int cells = static_cast<int>(std::floor(L));  // cells at least 1 d wide: a disc's rivals are in the 9 around it
    const double width = L / cells;
    std::vector<std::vector<int>> grid(static_cast<std::size_t>(cells * cells));
    std::vector<Vec3> beads;
    auto try_to_add = [&](Vec3 r) {
        const int cx = std::min(cells - 1, static_cast<int>(r.x / width)), cz = std::min(cells - 1, static_cast<int>(r.z / width));
        bool clear = true;
        for (int oz = -1; oz <= 1 && clear; ++oz)
            for (int ox = -1; ox <= 1 && clear; ++ox)
                for (const int b : grid[static_cast<std::size_t>(((cz + oz + cells) % cells) * cells + (cx + ox + cells) % cells)]) {
                    double dx = beads[b].x - r.x, dz = beads[b].z - r.z;
                    dx -= L * std::round(dx / L);
                    dz -= L * std::round(dz / L);
                    if (dx * dx + dz * dz < 1.0) clear = false;
                }
        if (!clear) return false;
        grid[static_cast<std::size_t>(cz * cells + cx)].push_back(static_cast<int>(beads.size()));
        beads.push_back(r);
        return true;
    };
    const long most_failures = std::lround(100.0 * L * L);
    for (long failures = 0; failures < most_failures;)
        failures = try_to_add({L * gsl_rng_uniform(rng.get()), 0.5, L * gsl_rng_uniform(rng.get())}) ? 0 : failures + 1;
    const int points = static_cast<int>(std::floor(L / 0.05));
    std::vector<int> order(static_cast<std::size_t>(points * points));
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = static_cast<int>(k);
    gsl_ran_shuffle(rng.get(), order.data(), order.size(), sizeof(int));
    const double spacing = L / points;
    for (const int k : order) try_to_add({(k % points + 0.5) * spacing, 0.5, (k / points + 0.5) * spacing});
    return beads;
}

}  // namespace

ChannelStart cut_channel(const std::vector<Vec3>& positions, const std::vector<Vec3>& velocities, double box_length,
                         bool rough, double gravity, unsigned long seed) {
    ChannelStart out;
    out.scene.length = box_length;
    out.scene.width = box_length;
    out.scene.gravity = gravity;
    // Smooth: the free spheres are the box's with 1/2 <= y <= L - 1/2, clear of both contact planes.
    // Rough: the beads lie on the plate at y = 1/2, and the box's spheres with 1 <= y <= L - 1 are
    // lifted by 1/2, so that each is at least 1 d above the beads' plane and d/2 below the wall.
    double lowest = 0.5, highest = box_length - 0.5, lift = 0.0;
    if (rough) {
        out.scene.beads = random_monolayer(box_length, seed);
        lowest = 1.0;
        highest = box_length - 1.0;
        lift = 0.5;
    }
    for (std::size_t i = 0; i < positions.size(); ++i) {
        const Vec3 r = positions[i];
        if (r.y < lowest || r.y > highest) continue;
        out.positions.push_back({r.x, r.y + lift, r.z});
        out.velocities.push_back(velocities[i]);
        out.kept.push_back(static_cast<int>(i));
    }
    return out;
}

}  // namespace edmd
