// One simulation from a config: the FCC start, the equilibration phase, the averaged production
// phase, and everything the run file records about it.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "channel.hpp"
#include "config.hpp"
#include "correlator.hpp"
#include "crystallisation_watch.hpp"
#include "simulation.hpp"

namespace edmd {

// The system at one instant, read without disturbing the dynamics.
struct Snapshot {
    double time = 0.0;
    std::int64_t collisions = 0;
    double offset = 0.0;  // Lees–Edwards Δ(t)
    std::vector<Vec3> positions, velocities;
    std::vector<std::array<std::int32_t, 3>> images;
    double unwrapped_offset = 0.0;  // γ̇ L t: box edges row (this, L, 0) unwrap position + image
    double kinetic_energy = 0.0;  // ½ Σ |Δu|²
    Vec3 momentum, fluctuating_momentum;
};

// One thermo record during production: instantaneous values, and the production sums up to then.
struct ThermoRecord {
    double time = 0.0;
    std::int64_t collisions = 0;
    double kinetic_energy = 0.0;  // ½ Σ |Δu|² at `time`
    Accumulators sums;            // since the start of production, completed up to `time`
};

// The virtual camera's frames ([sample] camera_frames): every sphere's continuous centre (with
// the camera's noise) and true lab-frame velocity, frame-major (frame k's spheres, in id order, at
// [k N, (k + 1) N)).
struct CameraFrames {
    std::vector<double> times;
    std::vector<Vec3> positions, velocities;
};

// The channel's own record ([scene] geometry = "channel"): its walls, which start sphere each free
// one was, and the balances every thermo_interval of production (the sums completed to each time).
struct ChannelRecord {
    ChannelScene scene;
    std::vector<std::int32_t> kept;
    std::vector<double> times, kinetic_energy;
    std::vector<Vec3> momentum;
    std::vector<ChannelSums> sums;
};

struct RunResult {
    RunConfig config;
    Snapshot initial, production_start;  // totals only
    Snapshot final;
    Accumulators production;  // sums over the production phase
    CorrelationSums correlations;  // ψ and MSD sums per block (empty when [sample] correlator = "off")
    std::vector<ThermoRecord> thermo;
    std::vector<Snapshot> frames;  // snapshots every snapshot_interval during production (the run file adds `final`)
    CameraFrames camera;
    std::optional<ChannelRecord> channel;  // geometry = "channel" only
    // The crystallisation watch, in time order, one record per instant: the start, the start of
    // production, every snapshot, every block's end, the final state.
    std::vector<SolidFractionRecord> solid_fraction;
    std::vector<SolidFractionRecord> solid_fraction_blocks;  // the record at each production block's end
    std::int64_t samples = 0;
    std::size_t correlator_bytes = 0;  // what the correlator's rings held at the end (memory per run)
    int threads = 1;  // threads used: 2 when a correlator was summed in the background (results never depend on it)
    Counters counters;
    double neighbour_shell = 0.0;  // the shell of the neighbour lists the run used; 0: cell lists
    std::int64_t equilibration_collisions = 0, production_collisions = 0;
    double wall_seconds = 0.0;
    // Wall seconds of the production phase alone: its collision rate is that of the fluid the
    // config asks for, free of the set-up and of melting the lattice.
    double production_wall_seconds = 0.0;
    // Wall seconds spent making the start (the compressed start's growth, or the lattice) in this
    // process: a resumed run makes its start again before it restores the checkpoint.
    double start_wall_seconds = 0.0;
};

// Progress reports: collisions done, collisions in total, wall seconds so far.
using ProgressFn = std::function<void(std::int64_t done, std::int64_t total, double seconds)>;
// Progress of the compressed start's growth: the packing fraction reached, wall seconds so far.
using StartProgressFn = std::function<void(double packing_fraction, double seconds)>;

// The system at time t >= sim.time() (extrapolated along the flights); with particles = false only
// the totals (energy, momenta), which is all the start and the start of production need.
Snapshot take_snapshot(const Simulation& sim, double t, bool particles = true);
inline Snapshot take_snapshot(const Simulation& sim) { return take_snapshot(sim, sim.time()); }

// Where and when a run saves its state, and whether it starts from a saved one.
struct CheckpointPolicy {
    std::string path;                           // "" = no checkpoints
    bool resume = false;                        // continue from `path`
    const volatile int* stop_requested = nullptr;  // set (by a signal handler): save and stop
};

// The cores a run may use, which never change its results: with 2 the correlator sums each batch
// on a second thread while the engine goes on (correlator.hpp).
struct RunResources {
    int threads = 1;
};

// A run stopped on request after writing its checkpoint.
struct Interrupted : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Throws SimulationError when the dynamics fail (overlap, collapse), CheckpointError when the
// checkpoint to resume from is missing or bad, Interrupted when stopped on request.
// A stop requested during the start (before any checkpoint exists) throws Interrupted too.
RunResult execute_run(const RunConfig& config, const ProgressFn& progress = {}, const CheckpointPolicy& checkpoints = {},
                      const StartProgressFn& start_progress = {}, const RunResources& resources = {});

// The channel's run ([scene] geometry = "channel", run_channel.cpp): the start cut into the channel,
// equilibration, production with the balance records and the camera; no correlator, no snapshots.
RunResult execute_channel_run(const RunConfig& config, const ProgressFn& progress, const CheckpointPolicy& checkpoints,
                              const StartProgressFn& start_progress);

// Averages derived from the production sums, in the paper's units.
struct ProductionAverages {
    double duration = 0.0;
    double temperature = 0.0;                  // time average of Σ|Δu|² / (3(N−1))
    std::array<double, 9> pressure{}, kinetic_pressure{}, collisional_pressure{};
    double collision_frequency = 0.0;          // per particle: 2 × collisions / (N t)
    double energy_dissipated = 0.0, shear_work = 0.0;
};
ProductionAverages production_averages(const RunResult& run);

}  // namespace edmd
