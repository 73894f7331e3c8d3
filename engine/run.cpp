#include "run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <limits>
#include <functional>
#include <optional>

#include "checkpoint.hpp"
#include "run_internal.hpp"
#include "camera_noise.hpp"
#include "initial_state.hpp"
#include "version.hpp"
#include "sha256.hpp"
#include "hard_spheres.hpp"

namespace edmd {

Snapshot take_snapshot(const Simulation& sim, double t, bool particles) {
    Snapshot s;
    s.time = t;
    s.collisions = sim.counters().collisions;
    s.offset = sim.offset(s.time);
    s.unwrapped_offset = sim.unwrapped_offset(s.time);
    if (particles) {
        s.positions.resize(sim.size());
        s.velocities.resize(sim.size());
        s.images.resize(sim.size());
        for (int i = 0; i < sim.size(); ++i) {
            sim.wrapped_position_at(i, s.time, s.positions[i], s.images[i]);
            s.velocities[i] = sim.velocity(i);
        }
    }
    s.kinetic_energy = sim.kinetic_energy_at(s.time);
    s.momentum = sim.momentum();
    s.fluctuating_momentum = sim.fluctuating_momentum_at(s.time);
    return s;
}

void add_camera_frame(CameraFrames& camera, const RunConfig& config, double t, int n,
                      const std::function<Vec3(int)>& position, const std::function<Vec3(int)>& velocity) {
    const auto frame = static_cast<std::int64_t>(camera.times.size());
    camera.times.push_back(t);
    for (int id = 0; id < n; ++id) {
        Vec3 r = position(id);
        if (config.camera_noise > 0.0)
            for (int axis = 0; axis < 3; ++axis) r[axis] += config.camera_noise * common::camera_noise(config.seed, frame, id, axis);
        camera.positions.push_back(r);
        camera.velocities.push_back(velocity(id));
    }
}

namespace {

// The list of frames: its length, then each snapshot.
void transfer_frames(StateWriter& out, const std::vector<Snapshot>& frames) {
    out.put(static_cast<std::uint64_t>(frames.size()));
    for (const Snapshot& s : frames) transfer_snapshot(out, s);
}

void transfer_frames(StateReader& in, std::vector<Snapshot>& frames) {
    std::uint64_t count = 0;
    in.get(count);
    if (count > 1000000000) throw CheckpointError("the snapshot count is impossible");
    frames.resize(count);
    for (Snapshot& s : frames) transfer_snapshot(in, s);
}

}  // namespace

RunResult execute_run(const RunConfig& config, const ProgressFn& progress, const CheckpointPolicy& checkpoints,
                      const StartProgressFn& start_progress, const RunResources& resources) {
    if (config.geometry == "channel") return execute_channel_run(config, progress, checkpoints, start_progress);
    double seconds_before = 0.0;  // wall time of the runs this one resumes
    const WallClock seconds(seconds_before);
    RunResult run = run_header(config);
    const std::int64_t total = run.equilibration_collisions + run.production_collisions;
    InitialState start = start_of_run(config, checkpoints, start_progress, seconds);
    run.start_wall_seconds = seconds() - seconds_before;
    Simulation sim(make_dynamics(config), std::move(start.positions), std::move(start.velocities));
    const int n = sim.size();
    std::optional<Correlator> correlator;
    const Summing summing = resources.threads > 1 ? Summing::background : Summing::now;
    if (config.correlator == "exact")
        correlator.emplace(n, Correlator::exact_shape(static_cast<int>(config.exact_lags), config.interval, summing),
                           static_cast<int>(config.blocks));
    if (config.correlator == "multitau") {
        CorrelatorShape shape;
        shape.levels = static_cast<int>(config.multitau_levels);
        shape.points = static_cast<int>(config.multitau_points);
        shape.averaging = static_cast<int>(config.multitau_averaging);
        shape.interval = config.interval;
        shape.summing = summing;
        correlator.emplace(n, shape, static_cast<int>(config.blocks));
    }
    bool averaging = false;
    double production_started = 0.0;  // seconds() when production began
    std::array<std::int64_t, 4> observed{};  // observations made of each kind (samples, thermo, frames, camera)

    // The crystallisation watch at time t >= sim.time() (the spheres extrapolated, the dynamics untouched).
    const double box_length = config.box_length();
    auto watch = [&](double t) {
        return record_solid_fraction(run.solid_fraction, t, sim.counters().collisions,
                                     [&] { return solid_fraction_at(sim, box_length, t); });
    };

    // Everything that evolves, in one fixed order: the checkpoint's payload, after the wall time.
    const std::string config_sha256 = common::sha256_hex(config_text(config));
    auto transfer_run = [&](auto& archive) {
        archive.io(averaging);
        archive.io(production_started);
        archive.io(observed);
        archive.io(run.samples);
        transfer_snapshot(archive, run.initial);
        transfer_snapshot(archive, run.production_start);
        archive.io(run.thermo);
        transfer_frames(archive, run.frames);
        archive.io(run.camera.times);
        archive.io(run.camera.positions);
        archive.io(run.camera.velocities);
        archive.io(run.solid_fraction);
        archive.io(run.solid_fraction_blocks);
    };
    auto save = [&] {
        StateWriter out;
        out.put(seconds());
        transfer_run(out);
        sim.save(out);
        if (correlator) correlator->save(out);
        write_checkpoint(checkpoints.path, config_sha256, engine_version(), out.bytes());
    };
    if (checkpoints.resume) {
        const std::string payload = read_checkpoint(checkpoints.path, config_sha256, engine_version());
        StateReader in(payload);
        try {
            in.get(seconds_before);
            transfer_run(in);
            sim.restore(in);
            if (correlator) correlator->restore(in);
        } catch (const CheckpointError& e) {
            throw CheckpointError(checkpoints.path + ": " + e.what());
        }
        if (!in.done()) throw CheckpointError(checkpoints.path + ": the checkpoint holds more than this config's state");
    } else {
        run.initial = take_snapshot(sim, sim.time(), false);
        watch(sim.time());
    }

    CollisionMilestones milestones(checkpoints, std::llround(config.checkpoint_interval * n), sim.counters().collisions,
                                   total, progress, seconds, save);
    auto after_steps = [&] { milestones.reached(sim.counters().collisions); };

    const std::int64_t equilibrated = run.equilibration_collisions;
    while (sim.counters().collisions < equilibrated) {
        const std::int64_t now = sim.counters().collisions;
        sim.run_collisions(std::min(equilibrated - now, milestones.room(now)));
        after_steps();
    }
    if (!averaging) {
        sim.begin_averaging();
        run.production_start = take_snapshot(sim, sim.time(), false);
        watch(sim.time());
        averaging = true;
        production_started = seconds();
    }

    // Observations at t0 + k·interval of each kind (run_internal.hpp).
    const double t0 = run.production_start.time;
    const std::int64_t first = run.production_start.collisions, target = first + run.production_collisions;
    // The production block of a state `done` collisions into production (blocks − 1 is the last;
    // the count reaches `blocks` when the last one ends), and the first `done` past block b: the end
    // of block b, where block_of(done) > b (for b = blocks − 1 the end of production).
    auto block_of = [&](std::int64_t done) { return done * config.blocks / run.production_collisions; };
    auto block_end = [&](std::size_t b) {
        return (static_cast<std::int64_t>(b + 1) * run.production_collisions + config.blocks - 1) / config.blocks;
    };
    std::int64_t next_block_end = block_end(run.solid_fraction_blocks.size());  // (beyond production once all are done)
    // A sample goes straight into the correlator's rings; D is taken less the first sample's (in
    // double), so the rings' single precision resolves the displacement, not the box.
    auto sample = [&](double t) {
        const std::int64_t done = sim.counters().collisions - first;
        const int block = static_cast<int>(std::min<std::int64_t>(block_of(done), config.blocks - 1));
        if (correlator->needs_reference()) {
            std::vector<Vec3> reference(n);
            for (int id = 0; id < n; ++id) reference[id] = sim.affine_free_position_at(id, t);
            correlator->set_reference(std::move(reference));
        }
        const SampleSlot slot = correlator->slot();
        sim.observe_at(t, correlator->reference().data(), slot.velocity, slot.displacement);
        correlator->commit(block);
        ++run.samples;
    };
    // The config's checks estimate the stored records at the initial temperature; a run that cools
    // (or heats) far from it can still outgrow them, and stops with an error before the memory does.
    constexpr std::size_t most_thermo_records = 20000000;
    const std::size_t most_frames = std::max<std::size_t>(1, (std::size_t{8} << 30) / (60 * static_cast<std::size_t>(n)));
    auto record_thermo = [&](double t) {
        if (run.thermo.size() >= most_thermo_records)
            throw SimulationError("the run has stored 2x10^7 thermo records (the temperature has moved far from its "
                                  "initial value, which set the estimate): raise [sample] thermo_interval");
        run.thermo.push_back({t, sim.counters().collisions, sim.kinetic_energy_at(t), sim.averages_at(t)});
    };
    auto record_frame = [&](double t) {
        if (run.frames.size() >= most_frames)
            throw SimulationError("the run has stored 8 GiB of snapshots (the temperature has moved far from its "
                                  "initial value, which set the estimate): raise [sample] snapshot_interval");
        run.frames.push_back(take_snapshot(sim, t));
        const Snapshot& s = run.frames.back();
        record_solid_fraction(run.solid_fraction, s.time, s.collisions,
                              [&] { return solid_fraction_of(s.positions, box_length, s.offset); });
    };
    // The virtual camera: what a tracking experiment sees, the continuous trajectories (position +
    // image · box edges) with its centroid noise, and, which it cannot see, the true velocities.
    auto record_camera = [&](double t) {
        const double L = box_length, shift = sim.unwrapped_offset(t);
        add_camera_frame(
            run.camera, config, t, n,
            [&](int id) {
                Vec3 r = sim.position_at(id, t);
                const std::array<std::int32_t, 3> image = sim.image(id);
                r.x += image[0] * L + image[1] * shift;
                r.y += image[1] * L;
                r.z += image[2] * L;
                return r;
            },
            [&](int id) {
                // The continuous trajectory's velocity: each re-entry took ±γ̇L off the box copy's v_x.
                Vec3 v = sim.velocity(id);
                v.x += sim.image(id)[1] * sim.boundary().image_speed();
                return v;
            });
    };
    const std::array<Observation, 4> observations = {
        Observation{correlator.has_value(), config.interval, sample},
        Observation{true, config.thermo_interval, record_thermo},
        Observation{true, config.snapshot_interval, record_frame},
        Observation{config.camera_frames > 0, config.camera_interval, record_camera, config.camera_frames}};
    while (sim.counters().collisions < target) {
        observe_until(observations, observed, t0, sim.next_event_time());
        sim.step();
        // Before after_steps(), which may save a checkpoint: a resumed run must not lose this record.
        // (One collision may end several blocks when there are fewer collisions than blocks.)
        while (sim.counters().collisions - first >= next_block_end) {
            const double value = watch(sim.time());
            run.solid_fraction_blocks.push_back({sim.time(), sim.counters().collisions, value});
            next_block_end = block_end(run.solid_fraction_blocks.size());
        }
        after_steps();
    }
    if (correlator) {
        run.correlations = correlator->finish();
        run.correlator_bytes = correlator->stored_bytes();
        run.threads = resources.threads;
    }
    run.production = sim.averages();
    run.final = take_snapshot(sim);
    record_solid_fraction(run.solid_fraction, run.final.time, run.final.collisions,
                          [&] { return solid_fraction_of(run.final.positions, box_length, run.final.offset); });
    run.counters = sim.counters();
    run.neighbour_shell = sim.neighbour_shell();
    run.wall_seconds = seconds();
    run.production_wall_seconds = run.wall_seconds - production_started;
    return run;
}

ProductionAverages production_averages(const RunResult& run) {
    ProductionAverages out;
    const auto& sums = run.production;
    const double L = run.config.box_length();
    const double volume = L * L * L;
    const double n = static_cast<double>(run.config.particles);
    out.duration = run.final.time - sums.start_time;
    const double t = out.duration;
    const auto& k = sums.kinetic;
    const std::array<double, 9> kinetic = kinetic_tensor(sums);
    for (int c = 0; c < 9; ++c) {
        out.kinetic_pressure[c] = kinetic[c] / (volume * t);
        out.collisional_pressure[c] = sums.collisional[c] / (volume * t);
        out.pressure[c] = out.kinetic_pressure[c] + out.collisional_pressure[c];
    }
    out.temperature = (k[0] + k[1] + k[2]) / (common::degrees_of_freedom(n) * t);
    const double collisions = static_cast<double>(run.final.collisions - sums.start_collisions);
    out.collision_frequency = 2.0 * collisions / (n * t);
    out.energy_dissipated = sums.dissipated;
    out.shear_work = shear_work(sums, run.config.shear_rate);
    return out;
}

}  // namespace edmd
