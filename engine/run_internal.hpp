// What a run does between its collisions, the same for the periodic box (run.cpp) and the channel
// (run_channel.cpp): observations at fixed times from the start of production, and progress
// reports, checkpoints and stop requests at fixed collision counts.
#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>

#include "initial_state.hpp"
#include "run.hpp"

namespace edmd {

// One kind of observation: every `interval` from the start of production, at most `limit` times.
// Every particle is extrapolated along its flight to the observation time, which leaves the
// particles, the calendar and so the collision sequence untouched.
struct Observation {
    bool active;
    double interval;
    std::function<void(double)> observe;
    std::int64_t limit = std::numeric_limits<std::int64_t>::max();
};

// Makes every observation due at or before `until` (at t0 + k interval), counting each kind's in
// `observed` (which a checkpoint keeps).
template <std::size_t K>
void observe_until(const std::array<Observation, K>& kinds, std::array<std::int64_t, K>& observed, double t0,
                   double until) {
    for (std::size_t kind = 0; kind < K; ++kind) {
        const Observation& o = kinds[kind];
        if (!o.active) continue;
        std::int64_t& count = observed[kind];
        for (double t = t0 + count * o.interval; count < o.limit && t <= until; t = t0 + ++count * o.interval)
            o.observe(t);
    }
}

// Checkpoints fall on fixed collision counts, so an interrupted and an uninterrupted run pass
// through the same ones; progress is reported every 2^16 collisions; a stop request saves (when
// checkpoints are kept) and throws Interrupted.
class CollisionMilestones {
public:
    CollisionMilestones(const CheckpointPolicy& policy, std::int64_t every, std::int64_t done, std::int64_t total,
                        const ProgressFn& progress, std::function<double()> seconds, std::function<void()> save)
        : policy_(policy), every_(every), total_(total), progress_(progress), seconds_(std::move(seconds)),
          save_(std::move(save)) {
        checkpointing_ = !policy.path.empty() && every > 0;
        next_checkpoint_ = checkpointing_ ? (done / every + 1) * every : std::numeric_limits<std::int64_t>::max();
        next_report_ = done + report_every;
    }
    // How many collisions may pass before the next milestone.
    std::int64_t room(std::int64_t done) const { return std::min(report_every, next_checkpoint_ - done); }
    // After the steps that brought the run to `done` collisions.
    void reached(std::int64_t done) {
        if (progress_ && done >= next_report_) {
            progress_(done, total_, seconds_());
            next_report_ = done + report_every;
        }
        if (checkpointing_ && done >= next_checkpoint_) {
            save_();
            next_checkpoint_ += every_;
        }
        if (policy_.stop_requested && *policy_.stop_requested) {
            if (policy_.path.empty()) throw Interrupted("stopped on request");
            save_();
            throw Interrupted("stopped on request; the state is saved in " + policy_.path);
        }
    }

private:
    static constexpr std::int64_t report_every = 1 << 16;
    const CheckpointPolicy& policy_;
    std::int64_t every_, total_;
    ProgressFn progress_;
    std::function<double()> seconds_;
    std::function<void()> save_;
    bool checkpointing_ = false;
    std::int64_t next_checkpoint_ = 0, next_report_ = 0;
};

// Wall seconds since construction, plus those of the runs this one resumes (`before`, read from a
// checkpoint after construction).
class WallClock {
public:
    explicit WallClock(const double& before) : before_(before), started_(std::chrono::steady_clock::now()) {}
    double operator()() const {
        return before_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    }

private:
    const double& before_;
    std::chrono::steady_clock::time_point started_;
};

// A run's result before it has run: its config and the lengths of its phases.
inline RunResult run_header(const RunConfig& config) {
    RunResult run;
    run.config = config;
    run.equilibration_collisions = config.equilibration_collisions();
    run.production_collisions = config.production_collisions();
    return run;
}

// The config's start (initial_state.hpp), reporting the compressed start's growth and stopping on
// request while it grows.
inline InitialState start_of_run(const RunConfig& config, const CheckpointPolicy& checkpoints,
                                 const StartProgressFn& start_progress, const WallClock& seconds) {
    return make_initial_state(config, [&](double packing_fraction) {
        if (checkpoints.stop_requested && *checkpoints.stop_requested)
            throw Interrupted("stopped on request while making the compressed start");
        if (start_progress) start_progress(packing_fraction, seconds());
    });
}

// A snapshot's fields in a checkpoint (save and restore alike).
template <typename Archive, typename Snap>
void transfer_snapshot(Archive& archive, Snap& s) {
    archive.io(s.time);
    archive.io(s.collisions);
    archive.io(s.offset);
    archive.io(s.unwrapped_offset);
    archive.io(s.positions);
    archive.io(s.velocities);
    archive.io(s.images);
    archive.io(s.kinetic_energy);
    archive.io(s.momentum);
    archive.io(s.fluctuating_momentum);
}

// Appends a camera frame at time t of n spheres: each continuous centre from `position(id)`, with
// the config's noise (common/camera_noise.hpp), and the velocity from `velocity(id)`.
void add_camera_frame(CameraFrames& camera, const RunConfig& config, double t, int n,
                      const std::function<Vec3(int)>& position, const std::function<Vec3(int)>& velocity);

}  // namespace edmd
