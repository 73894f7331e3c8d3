// The run configuration: one struct filled from TOML, validated in one place, and echoed into
// every output file as canonical text. The key table in config.cpp is the single source of truth
// for names, units, defaults and allowed ranges (`edsim keys` prints it).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "dynamics.hpp"

namespace edmd {

struct RunConfig {
    // [system]
    std::int64_t particles = 500;      // N; the FCC start needs N = 4k³
    double packing_fraction = 0.50;    // φ = N π d³ / (6 V)
    std::string start = "fcc";         // initial positions: "fcc", "compressed" or "file"
    std::string start_file;            // start = "file": the H5MD or XYZ file (relative: to the config's folder)
    std::int64_t start_frame = -1;     // start = "file": which frame; 0 = first, -1 = last, -k = k-th from last
    std::string start_file_sha256;     // start = "file": the file's SHA-256, filled in when the config is read
    double growth_rate = 0.05;         // compressed start: dσ/dt of the Lubachevsky–Stillinger growth
    double temperature = 1.0;          // initial temperature T0 (k_B T in units of m, d, τ)
    // [dynamics]
    double restitution = 1.0;          // e; 1 = elastic
    double shear_rate = 0.0;           // γ̇; 0 = plain periodic box
    double tc_time = 0.0;              // TC-model contact time; 0 = off
    // [run]
    std::int64_t seed = 1;
    double equilibration = 2e4;        // collisions per particle
    double production = 2e5;           // collisions per particle
    std::int64_t blocks = 10;          // production blocks for error bars
    double overlap_tolerance = 1e-9;   // largest overlap (in d) a run may show before it fails
    double checkpoint_interval = 1e4;  // collisions per particle between checkpoints; 0 = none
    std::string neighbours = "auto";   // how partners are found: "auto", "cells" or "lists"
    double neighbour_shell = 0.0;      // δ of the neighbour lists (d); 0 = from φ (neighbour_shell_for)
    // [sample]
    double interval = 0.005;           // time between samples of ψ and the MSD
    double thermo_interval = 1.0;      // time between thermo records
    double snapshot_interval = 10.0;   // time between stored snapshots
    std::string correlator = "multitau";
    std::int64_t exact_lags = 1000;    // lags of the exact correlator, in samples
    std::int64_t multitau_levels = 20;
    std::int64_t multitau_points = 16;
    std::int64_t multitau_averaging = 2;
    // The virtual camera: camera_frames frames of every sphere, camera_interval apart from the start
    // of production (0 frames = off), each centre blurred by Gaussian noise of camera_noise (d).
    std::int64_t camera_frames = 0;
    double camera_interval = 0.01;
    double camera_noise = 0.0;
    // [scene] The experiment's channel (engine/channel.hpp) instead of the periodic box: the start's
    // box with walls across y, gravity along x, a rough wall of fixed beads or a smooth plate.
    std::string geometry = "periodic";
    double gravity = 1.0;
    std::string rough_wall = "beads";

    // Derived quantities, not keys.
    std::string start_file_path;  // start_file as found from the config's folder (set by parse_config)
    // start = "file": the file's box edge (set by parse_config), which box_length() returns, so that
    // the run's box is the file's bit for bit (cbrt(N π / (6 φ)) misses many edges by an ulp).
    double start_box_length = 0.0;
    double box_length() const;
    double number_density() const;
    std::int64_t equilibration_collisions() const;
    std::int64_t production_collisions() const;
};

// A bad config: the message names the file, the key and the allowed range.
struct ConfigError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// One documented key of the config file.
struct KeyDoc {
    std::string section, name, unit, default_value, allowed, meaning;
    bool file_start_only = false;  // stated, and written in config_text, only with start = "file"
    bool camera_only = false;      // written in config_text only with camera_frames > 0
    bool channel_only = false;     // stated, and written in config_text, only with geometry = "channel"
};

// The keys a config's TOML text states, each read and checked against its own range, and the names
// of those stated: no file start resolved and no cross-key rule checked yet (parse_config, in
// config_file.hpp, does both). Keys of a file start are refused unless start = "file".
struct StatedConfig {
    RunConfig config;
    std::vector<std::string> stated;  // the names of the keys the text states
    bool states(const std::string& name) const;
};
StatedConfig read_config_keys(const std::string& toml_text, const std::string& source);

// The canonical text of a config: every key, in table order, with the value in force; the keys of
// the file start only with start = "file" (the text of other configs is as it was before them).
// parse_config(config_text(c)) == c for every valid c.
std::string config_text(const RunConfig& config);

// The neighbour-list shell a run uses, 0 for cell lists. "auto" takes lists at rest from φ = 0.4 up,
// where they are faster, with δ = 2.8 √λ (λ the Enskog mean free path, 1 / (√2 π ρ g(1)), g(1) of
// Carnahan–Starling): a fit to measured optima (0.8 at φ = 0.4, 0.6 at 0.45 and 0.5, 0.4 at 0.59;
// make bench-shell, N = 32000). From cache_resident_spheres (tuning.hpp) on, below melting
// (φ < 0.545), 4.5 √λ: there a shell exit's rebuild misses memory many times over, and at
// N = 256000 the optimum moved to 0.7–0.9 at φ = 0.45 and 0.5, while at 0.59 (caged) it stayed at
// 0.4 (bench/shell.sh). Never above 0.9. Under shear, always cell lists.
double neighbour_shell_for(const RunConfig& config);

// The dynamics of the run (dynamics.hpp): its box, shear, restitution, TC time, overlap tolerance
// and neighbour shell.
Dynamics make_dynamics(const RunConfig& config);

// Checks the cross-key rules (N = 4k³, box large enough for the cell list, ...); throws ConfigError.
void validate(const RunConfig& config, const std::string& source);

// The sampling rules: intervals of at least 1/1000 of the Enskog mean free time at the initial
// temperature, at most 10^7 thermo records and 4 GiB of snapshots over the production phase as
// estimated at that temperature (a run that outgrows them anyway stops with an error).
void check_sampling(const RunConfig& config, const std::string& source);

const std::vector<KeyDoc>& config_keys();

}  // namespace edmd
