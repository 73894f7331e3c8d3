// The experiment's own analysis of tracked particles (Orpe, Kumaran, Reddy & Kudrolli; Orpe &
// Kudrolli 2007), applied to track tables (track_table.hpp), whether from a camera or from edsim's
// virtual one: layers parallel to the rough wall, a particle counted in a layer only while its
// centre is inside it, velocities from displacements over the time in which the layer's mean flow
// moves `travel` (0.1 d), ψ of their fluctuations per layer, the affine-free MSD per direction,
// the mean velocity and strain-rate profile and the number density across the channel. With the
// true velocities in the table (a simulation), ψ also from those, over the same pairs, so that
// the bias of the displacement method is measured where nothing else differs.
//
// Geometry: the flow along x, the walls across y, the vorticity along z; s = direction (y − wall)
// is the distance from the rough wall's plane, layer k holds k w <= s < (k + 1) w.
#pragma once

#include <cstdint>
#include <vector>

#include "table.hpp"
#include "track_table.hpp"

namespace analysis {

struct TrackOptions {
    double wall = 0.0;            // y of the rough wall's plane
    int direction = 1;            // +1: the flow lies at y > wall; -1: at y < wall
    double layer_width = 1.0;     // d
    int layers = 5;               // layers 0 .. layers − 1
    double travel = 0.1;          // d: the mean-flow travel that sets each layer's velocity interval
    double profile_bin = 0.25;    // d: bins of the velocity profile
    double density_bin = 0.05;    // d: bins of the number density
    std::int64_t max_lag = 200;   // frames
    int blocks = 10;              // the jackknife's blocks of origin frames (per table)
    // The planar bond order per layer in the vorticity plane (x-z) needs x and z periodic, of one
    // length `box` (a simulation's); 0 = not computed. Every q6_every-th frame is used.
    double box = 0.0;
    std::int64_t q6_every = 10;
    // Without a box: true = the planes are a camera's open window (q6 from the bonds of centres
    // away from its edges); false = no q6 (the coordinates may be unwrapped periodic ones, whose
    // neighbours lie a period away).
    bool open_window = false;
    // > 0: every layer's displacement interval, in frames, instead of the travel rule (a flow without
    // mean motion, where the rule has no interval to give).
    int velocity_frames = 0;
};

// Adds a tracking camera's centroid noise to every centre of `table` (common/camera_noise.hpp):
// Gaussian of standard deviation `sigma` on each coordinate, drawn from (seed, frame, particle).
void add_centroid_noise(TrackTable& table, double sigma, std::int64_t seed);

struct TrackTables {
    Table profile, density, layers;
    std::vector<Table> psi, msd;  // one per layer
};

// Throws InputError when the tables do not allow the analysis (no frame pair, a layer width or
// bin that is not positive, fewer frames than blocks).
TrackTables track_tables(const std::vector<TrackTable>& tracks, const TrackOptions& options, const std::string& command);

}  // namespace analysis
