// The crystallisation watch: the fraction of solid-like spheres (ten Wolde, Ruiz-Montero & Frenkel,
// J. Chem. Phys. 104, 9932 (1996); common/solid_order.hpp) recorded while a run goes, so that its
// file says when it crystallised and not only whether its last frame is a crystal. It reads
// positions extrapolated along the flights, as every observer does, and never touches the dynamics.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "simulation.hpp"
#include "vec3.hpp"

namespace edmd {

// One measurement: the solid fraction of the spheres at `time`, after `collisions` collisions.
struct SolidFractionRecord {
    double time = 0.0;
    std::int64_t collisions = 0;
    double value = 0.0;
};

// The solid fraction of positions in a box of edge L whose images at y ± L are shifted by ± offset.
double solid_fraction_of(const std::vector<Vec3>& positions, double box_length, double offset);

// The solid fraction of the system at time t >= sim.time(), the spheres extrapolated to t.
double solid_fraction_at(const Simulation& sim, double box_length, double t);

// Appends the record of the instant (t, collisions) to `series` and returns its value; when the
// last record is of that very instant (the start of production is also the first snapshot, the
// end of the last block is the final state) it is returned instead, and `measure` is not called.
double record_solid_fraction(std::vector<SolidFractionRecord>& series, double t, std::int64_t collisions,
                             const std::function<double()>& measure);

}  // namespace edmd
