// start = "file": a run begins from spheres stored in a file, either an H5MD file (a snapshot of an
// edsim run file, or any H5MD file with particles/<group>/position and box edges) or a plain XYZ
// file. N and φ are the file's; so is T0 when the file holds velocities. The rules (which boxes,
// which positions, which frames) are in engine/README.md, "Starts".
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "config.hpp"
#include "vec3.hpp"

namespace edmd {

// A centre may lie outside [0, L) by this much times L and still count as round-off (it is wrapped
// into the box); farther out is an error. A stated packing fraction (or temperature) agrees with
// the file's when within this relative difference.
constexpr double start_file_tolerance = 1e-9;

// One frame as a file stores it, before any check.
struct StoredFrame {
    std::vector<Vec3> positions;
    std::vector<Vec3> velocities;   // empty when the file holds none
    std::array<double, 9> edges{};  // the box vectors as rows: a, b, c
};

// Frame `frame` of a file: 0 is the first, −1 the last, −k the k-th from the end. They throw
// ConfigError naming the file and what is wrong with it (missing datasets, shapes, frames out of
// range, text that is not a number, a file cut short, a sheared run's frame).
StoredFrame read_h5md_frame(const std::string& path, std::int64_t frame);
StoredFrame read_xyz_frame(const std::string& path, std::int64_t frame);

// A frame that passed the checks: a cubic box of edge `box_length` without tilt, every centre in
// [0, L), no two spheres overlapping by more than the tolerance, finite velocities (if any).
struct StartFrame {
    std::vector<Vec3> positions;
    std::vector<Vec3> velocities;  // as in the file (at rest: the fluctuating velocities); may be empty
    double box_length = 0.0;
};

// Reads frame `frame` of `path` (H5MD if HDF5 can open it, otherwise XYZ) and checks it.
StartFrame read_start_frame(const std::string& path, std::int64_t frame, double overlap_tolerance);

// Which of the keys a file start determines the config stated itself (they must then agree).
struct StatedKeys {
    bool particles = false, packing_fraction = false, temperature = false;
};

// Called while parsing a config with start = "file": resolves start_file against `folder` (the
// config's folder; "" = the current directory), reads and checks the frame, and fills particles,
// packing_fraction, temperature (when the file has velocities) and start_file_sha256 from it.
// Throws ConfigError naming `source`, the start file and the problem.
void resolve_file_start(RunConfig& config, const StatedKeys& stated, const std::string& source,
                        const std::string& folder);

// The positions of a resolved file start, and its velocities in this run's lab frame (the file's
// plus the mean flow γ̇ (y − L/2) e_x under shear), or no velocities when the file has none.
// Throws ConfigError when the file is no longer the one the config was resolved with.
StartFrame load_file_start(const RunConfig& config);

}  // namespace edmd
