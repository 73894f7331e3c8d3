// What the analysis reads from a run file. The run file is the only interface to the engine: this
// code includes no engine header and parses the stored config text itself.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "input_error.hpp"
#include "state_point.hpp"

namespace analysis {


// Correlator sums of one run: [block][lag][component] and origin counts [block][lag].
struct Correlations {
    std::vector<double> lag;       // τ
    std::vector<std::int64_t> lag_steps;
    int blocks = 0;
    std::vector<double> sum;       // [block][lag][components]
    std::vector<std::int64_t> origins;
    int components = 0;            // 9 for vacf, 3 for msd
};

// The crystallisation watch of a run (edsim's /results/solid_fraction): every record's collision
// count, time and solid fraction, in time order, and the collision count at which production began
// (/parameters/counters/equilibration_collisions). `present` is false for a run file of an engine
// before the watch; production_start is read either way.
struct SolidFractionSeries {
    bool present = false;
    std::vector<std::int64_t> step;
    std::vector<double> time, value;
    std::int64_t production_start = 0;
};

// What the summary table needs besides the correlations.
struct RunTotals {
    double pressure[9] = {};         // production average, row-major
    // The error of P_xy from the thermo series (the tensor averaged over each thermo interval):
    // the scatter of the means of 10 consecutive batches of records, over √10. nan without records.
    double pressure_xy_error = std::nan("");
    double collision_frequency = 0.0;
    std::int64_t overlaps = 0;
    double max_overlap = 0.0;  // deepest overlap seen, in d
    double wall_seconds = 0.0, collisions_per_second = 0.0;
    std::vector<double> final_positions;   // the last frame, [N][3]
    std::vector<double> final_velocities;  // the last frame, [N][3], lab frame
    double box_length = 0.0, final_offset = 0.0;
    SolidFractionSeries solid_fraction;
    // The time (τ) at which each production block ended (/results/solid_fraction_block/time);
    // empty for a run file of an engine before the watch.
    std::vector<double> block_end_time;
};

struct RunData {
    std::string path, config_sha256;  // the config's hash: stable, unlike the file's (wall clock)
    StatePoint state;
    double temperature = 0.0;      // production average
    Correlations vacf, msd;
    RunTotals totals;
};

// The stored snapshots: positions [F][N][3] and the Lees–Edwards offset and box edge of each frame,
// with the run's state point (runs are pooled per state point).
struct Frames {
    std::string path;
    StatePoint state;
    std::vector<std::vector<double>> positions;
    std::vector<std::int64_t> steps;  // collisions
    std::vector<double> times, offsets;
    double box_length = 0.0;
};
// Throws InputError naming the file when it is not an edsim run file or its snapshots are missing,
// empty or of the wrong shape.
Frames read_frames(const std::string& path);

// What a run was: its state point and protocol (from the stored config) and its box edge (the
// first stored frame's, which is the engine's box bit for bit).
struct RunParameters {
    std::string path;
    StatePoint state;
    RunProtocol protocol;
    double box_length = 0.0;
};
RunParameters read_parameters(const std::string& path);

// Reads what the tables need; `need_vacf` / `need_msd` make those groups required (the msd is read
// when present in any case, for D).
RunData read_run(const std::string& path, bool need_vacf, bool need_msd);

}  // namespace analysis
