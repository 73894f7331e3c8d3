// A disordered start for dense runs: random positions at low density, grown to the target packing
// fraction by Lubachevsky–Stillinger event-driven growth (Lubachevsky & Stillinger, J. Stat. Phys.
// 60, 561 (1990)). An FCC start at φ ≥ 0.5 stays a superheated crystal (DESIGN.md); this one is a
// dense disordered packing that the run's equilibration then relaxes.
#pragma once

#include <cstdint>
#include <vector>

#include "vec3.hpp"

namespace edmd {

struct Compression {
    double box_length = 0.0;    // the run's box: the spheres grow in it, the box does not shrink
    double growth_rate = 0.05;  // dσ/dt, in d/τ: slower growth gives a more relaxed packing
    double temperature = 1.0;   // kept by rescaling the velocities (growth heats the spheres)
    unsigned long seed = 1;
};

struct CompressedState {
    std::vector<Vec3> positions;   // in [0, L)³, every pair at least 1 d apart
    std::vector<Vec3> velocities;  // Σ v = 0, Σ |v|² = 3 (N − 1) T0 exactly
    double start_packing_fraction = 0.0;
    std::int64_t collisions = 0;
};

// Places N spheres at random (random sequential addition at diameter σ0, where φ0 = min(φ, 0.25))
// and grows their diameter σ(t) = σ0 + growth_rate · t until σ = 1 (plus 1e-9, so every gap is
// positive). Each step is exact event-driven dynamics; pairs are predicted against all others
// (O(N) per event), so the start is meant for N up to about 10^4. Throws SimulationError when the
// packing jams before the target (growth stalls near random close packing, φ ≈ 0.64).
CompressedState compressed_start(int particles, const Compression& c);

}  // namespace edmd
