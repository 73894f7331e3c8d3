// A run of the experiment's channel ([scene] geometry = "channel"; engine/channel.hpp): the
// config's start (fcc or compressed) in the cubic box of edge L, cut into the channel, then the
// equilibration phase and the production phase with its balance records and its camera.
#include <chrono>
#include <cmath>

#include "checkpoint.hpp"
#include "initial_state.hpp"
#include "run.hpp"
#include "run_internal.hpp"
#include "sha256.hpp"
#include "version.hpp"

namespace edmd {

namespace {

// The channel at time t >= sim.time(): totals always, every free sphere's position in the box,
// velocity and images crossed (x, 0, z) when `particles`.
Snapshot channel_snapshot(const Channel& sim, double t, bool particles) {
    Snapshot s;
    s.time = t;
    s.collisions = sim.counters().collisions;
    if (particles)
        for (int i = 0; i < sim.size(); ++i) {
            s.positions.push_back(sim.position_at(i, t));
            s.velocities.push_back(sim.velocity_at(i, t));
            const auto image = sim.image(i);
            s.images.push_back({image[0], 0, image[1]});
        }
    s.kinetic_energy = sim.kinetic_energy_at(t);
    s.momentum = sim.momentum_at(t);
    s.fluctuating_momentum = s.momentum;  // no imposed flow in the channel: Δu = v
    return s;
}

}  // namespace

RunResult execute_channel_run(const RunConfig& config, const ProgressFn& progress, const CheckpointPolicy& checkpoints,
                              const StartProgressFn& start_progress) {
    double seconds_before = 0.0;  // wall time of the runs this one resumes
    const WallClock seconds(seconds_before);
    RunResult run = run_header(config);
    const std::int64_t total = run.equilibration_collisions + run.production_collisions;
    InitialState start = start_of_run(config, checkpoints, start_progress, seconds);
    run.start_wall_seconds = seconds();
    ChannelStart cut = cut_channel(start.positions, start.velocities, config.box_length(), config.rough_wall == "beads",
                                   config.gravity, static_cast<unsigned long>(config.seed) + 1);
    Channel sim(cut.scene, make_dynamics(config), std::move(cut.positions), std::move(cut.velocities));
    ChannelRecord& record = run.channel.emplace();
    record.scene = std::move(cut.scene);
    record.kept.assign(cut.kept.begin(), cut.kept.end());
    const int n = sim.size();

    bool averaging = false;
    double production_started = 0.0;  // seconds() when production began
    std::array<std::int64_t, 2> observed{};  // balance records and camera frames made
    auto transfer_run = [&](auto& archive) {
        archive.io(averaging);
        archive.io(production_started);
        archive.io(observed);
        transfer_snapshot(archive, run.initial);
        transfer_snapshot(archive, run.production_start);
        archive.io(record.times);
        archive.io(record.kinetic_energy);
        archive.io(record.momentum);
        archive.io(record.sums);
        archive.io(run.camera.times);
        archive.io(run.camera.positions);
        archive.io(run.camera.velocities);
    };
    const std::string config_sha256 = common::sha256_hex(config_text(config));
    auto save = [&] {
        StateWriter out;
        out.put(seconds());
        transfer_run(out);
        sim.save(out);
        write_checkpoint(checkpoints.path, config_sha256, engine_version(), out.bytes());
    };
    if (checkpoints.resume) {
        const std::string payload = read_checkpoint(checkpoints.path, config_sha256, engine_version());
        StateReader in(payload);  // a view: the payload must outlive it
        try {
            in.get(seconds_before);
            transfer_run(in);
            sim.restore(in);
        } catch (const CheckpointError& e) {
            throw CheckpointError(checkpoints.path + ": " + e.what());
        }
        if (!in.done()) throw CheckpointError(checkpoints.path + ": the checkpoint holds more than this config's state");
    } else {
        run.initial = channel_snapshot(sim, sim.time(), false);
    }
    CollisionMilestones milestones(checkpoints, std::llround(config.checkpoint_interval * config.particles),
                                   sim.counters().collisions, total, progress, seconds, save);

    while (sim.counters().collisions < run.equilibration_collisions) {
        const std::int64_t now = sim.counters().collisions;
        sim.run_collisions(std::min(run.equilibration_collisions - now, milestones.room(now)));
        milestones.reached(sim.counters().collisions);
    }
    if (!averaging) {
        sim.begin_averaging();
        run.production_start = channel_snapshot(sim, sim.time(), false);
        averaging = true;
        production_started = seconds();
    }

    const double t0 = run.production_start.time;
    auto record_balance = [&](double t) {
        record.times.push_back(t);
        record.kinetic_energy.push_back(sim.kinetic_energy_at(t));
        record.momentum.push_back(sim.momentum_at(t));
        record.sums.push_back(sim.sums_at(t));
    };
    // The camera sees the continuous centres (position + the boxes crossed in x and z).
    auto record_camera = [&](double t) {
        add_camera_frame(
            run.camera, config, t, n, [&](int i) { return sim.continuous_position_at(i, t); },
            [&](int i) { return sim.velocity_at(i, t); });
    };
    const std::array<Observation, 2> observations = {
        Observation{true, config.thermo_interval, record_balance},
        Observation{config.camera_frames > 0, config.camera_interval, record_camera, config.camera_frames}};
    const std::int64_t target = run.production_start.collisions + run.production_collisions;
    while (sim.counters().collisions < target) {
        observe_until(observations, observed, t0, sim.next_event_time());
        sim.step();
        milestones.reached(sim.counters().collisions);
    }
    run.production.start_time = t0;
    run.production.start_collisions = run.production_start.collisions;
    run.production.dissipated = sim.sums_at(sim.time()).dissipated;
    run.final = channel_snapshot(sim, sim.time(), true);
    run.counters = sim.counters();
    run.wall_seconds = seconds();
    run.production_wall_seconds = run.wall_seconds - production_started;
    return run;
}

}  // namespace edmd
