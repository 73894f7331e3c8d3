// The brute-force collision predictor: every pair, every periodic and Lees–Edwards image, O(N²).
// It shares nothing with the fast path but the two-sphere kernel, and is the test oracle for it.
#pragma once

#include "simulation.hpp"

namespace edmd {

struct PredictedCollision {
    int i = -1, j = -1;  // i < j
    double time = 0.0;   // absolute time
};

// The earliest collision that free flight from the engine's current state leads to.
PredictedCollision brute_force_next_collision(const Simulation& sim);

// The deepest overlap of any pair at time t, by brute force over all pairs (nearest images).
double deepest_overlap_at(const Simulation& sim, double t);

}  // namespace edmd
