// Tracked-particle tables, as a particle-tracking experiment writes them (the trackpy convention:
// one row per particle and frame) and as edsim's virtual camera writes them for a simulated scene.
// Format (analysis/README.md, "Track tables"):
// - CSV: a header row naming the columns, comma-separated, in any order; frame, particle, t, x, y, z
//   are required, vx, vy, vz (the true velocities, which only a simulation knows) optional, all
//   three or none; other columns are ignored. One row per (frame, particle), sorted by frame.
// - HDF5: one-dimensional datasets of one length at the root, named as the CSV columns.
// Lengths in sphere diameters d, times in any unit (the tables keep it). Frames are numbered by
// integers on a uniform clock: t = t0 + (frame − frame0) Δt; a missing frame number is a gap.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace analysis {

struct TrackTable {
    std::string path;
    bool has_velocity = false;
    // One entry per row, in the file's order (sorted by frame).
    std::vector<std::int64_t> frame, particle;
    std::vector<double> t, x, y, z, vx, vy, vz;
    std::vector<std::size_t> line;  // CSV: each row's line in the file (for messages; empty for HDF5)
    double frame_interval = 0.0;  // Δt (0 for a single frame)
    // An edsim channel's run file: x and z are periodic with this length (/results/channel/length); 0 otherwise.
    double periodic_length = 0.0;
    std::size_t size() const { return frame.size(); }
};

// Reads and checks a track table (CSV, or HDF5 when the file is one). Throws InputError naming the
// file, the row (1 = the first row after the header) and the problem: a missing column, a field
// that is not a number (frame and particle: not an integer), a row of the wrong length, frames out
// of order, a (frame, particle) given twice, times off the uniform frame clock, no rows.
TrackTable read_track_table(const std::string& path);

}  // namespace analysis
