// The physics a Simulation is given (the box, the shear, how spheres collide) and the error that
// stops a run when the dynamics itself fails. Apart from simulation.hpp so that the config, the
// start and the tests can name them without the engine's internals.
#pragma once

#include <stdexcept>
#include <string>

#include "tuning.hpp"

namespace edmd {

// How spheres collide, and what the run checks of itself: the dynamics less the box.
struct CollisionRule {
    double restitution = 1.0;
    double tc_time = 0.0;             // TC model: e = 1 within tc_time of a sphere's previous collision
    double overlap_tolerance = 1e-9;  // a larger overlap stops the run
    double neighbour_shell = 0.0;     // δ > 0: neighbour lists at rest (simulation.hpp); 0: cell lists
    // From this many spheres on, events are read ahead (Simulation::prefetch_ahead): a speed knob
    // that never changes a result. Measured on the bench machine (φ = 0.5 at rest, paired runs): at
    // N = 32000, whose ~15 MB of state sit in the last-level cache, the extra instructions cost
    // 4 %; at N = 108000 reading ahead gains 4 %, at 256000 14 %.
    int read_ahead_from = cache_resident_spheres;
};

// What a run needs to know about the physics, independent of how its start was made: the cubic
// box, its shear rate (Lees–Edwards, lees_edwards.hpp) and the collision rule.
struct Dynamics : CollisionRule {
    double box_length = 0.0;
    double shear_rate = 0.0;
};

// A failure of the dynamics itself (overlap beyond tolerance, inelastic collapse): the run stops.
// The error of a sphere that collides `count` times in a row within `interval`: inelastic collapse
// for e < 1 (with the advice to raise e or use the TC model), round-off at an extreme time scale
// for e = 1, where raising the restitution is no advice at all.
std::string rapid_collisions_message(int sphere, int count, double interval, const std::string& when,
                                     double restitution);

struct SimulationError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

}  // namespace edmd
