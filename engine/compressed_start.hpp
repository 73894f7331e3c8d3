// A disordered start for dense runs: random positions at low density, grown to the target packing
// fraction by Lubachevsky–Stillinger event-driven growth (Lubachevsky & Stillinger, J. Stat. Phys.
// 60, 561 (1990)). An FCC start at φ ≥ 0.5 stays a superheated crystal (docs/design.md); this one is a
// dense disordered packing that the run's equilibration then relaxes.
//
// The start takes what it needs (N, the box, the growth rate, the temperature and the seed) and
// returns positions only: the run's velocities are drawn afterwards from the seed, exactly as for
// the FCC start (initial_state.hpp), so the two starts differ in their positions alone.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "vec3.hpp"

namespace edmd {

struct Compression {
    double box_length = 0.0;    // the run's box: the spheres grow in it, the box does not shrink
    double growth_rate = 0.05;  // dσ/dt, in d/τ at T = 1: slower growth gives a more relaxed packing
    double temperature = 1.0;   // of the growth's own velocities, kept by rescaling (growth heats)
    unsigned long seed = 1;
    // Called with the packing fraction reached, every 2^16 events: a long growth (minutes at
    // N = 10^6) shows its progress and can be stopped (the callback may throw).
    std::function<void(double packing_fraction)> progress;
};

struct CompressedStart {
    std::vector<Vec3> positions;  // in [0, L)³, every pair at least 1 d apart, sorted by cell
    double start_packing_fraction = 0.0;
    std::int64_t collisions = 0;  // of the growth
    std::int64_t events = 0;      // collisions, cell crossings and stale predictions
};

// Places N spheres at random (random sequential addition at diameter σ0, where φ0 = min(φ, 0.25))
// and grows their diameter σ(t) = σ0 + growth_rate · t until σ = 1 (plus 1e-9, so every gap is
// positive). Each step is exact event-driven dynamics. Partners are found in the 27 cells around a
// sphere (cells at least one final diameter wide), and events are kept in the engine's calendar, so
// an event costs the same whatever N. Throws SimulationError when the packing jams before the
// target (growth stalls near random close packing, φ ≈ 0.64, sooner the faster it grows).
CompressedStart compressed_start(int particles, const Compression& c);

// The growth alone, from given positions (no pair closer than sigma0) and velocities, the spheres
// kept in the given order; compressed_start calls it, and the tests check it against a brute-force
// growth.
struct GrowthResult {
    std::vector<Vec3> positions;  // in [0, L)³
    std::int64_t collisions = 0, events = 0;
};
GrowthResult grow_spheres(const std::vector<Vec3>& positions, const std::vector<Vec3>& velocities, double box_length,
                          double sigma0, double growth_rate, double sigma_end, double temperature,
                          std::int64_t max_collisions, const std::function<void(double)>& progress = {});

}  // namespace edmd
