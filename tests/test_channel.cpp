// The wall-bounded scene (engine/channel.hpp) in whole systems: every collision of random small
// channels (free pairs, beads, plate and wall; with and without gravity) against a brute-force
// search over every pair, bead and image; the balances of energy and momentum to round-off; a
// saved state that continues bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <vector>

#include "channel.hpp"
#include "config_file.hpp"
#include "run.hpp"
#include "kernels.hpp"
#include "wall_kernels.hpp"

namespace {

using edmd::Channel;
using edmd::ChannelStep;
using edmd::Vec3;

// A random channel of edge L and width H: beads placed at random with centres in y < 1, free
// spheres at random (none overlapping another or a bead, periodic in x and z), Gaussian velocities.
struct RandomChannel {
    edmd::ChannelScene scene;
    std::vector<Vec3> positions, velocities;
};

double periodic_distance(Vec3 a, Vec3 b, double L) {
    Vec3 d = a - b;
    d.x -= L * std::round(d.x / L);
    d.z -= L * std::round(d.z / L);
    return edmd::norm(d);
}

RandomChannel random_channel(unsigned seed, double L, double H, int beads, int spheres, double gravity) {
    std::mt19937_64 random(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::normal_distribution<double> gauss(0.0, 1.0);
    RandomChannel out;
    out.scene.length = L;
    out.scene.width = H;
    out.scene.gravity = gravity;
    for (int tries = 0; static_cast<int>(out.scene.beads.size()) < beads && tries < 100000; ++tries)
        out.scene.beads.push_back({L * unit(random), unit(random), L * unit(random)});
    for (int tries = 0; static_cast<int>(out.positions.size()) < spheres && tries < 100000; ++tries) {
        const Vec3 r{L * unit(random), 0.5 + (H - 1.0) * unit(random), L * unit(random)};
        bool clear = true;
        for (const Vec3& b : out.scene.beads) clear = clear && periodic_distance(r, b, L) > 1.0;
        for (const Vec3& q : out.positions) clear = clear && periodic_distance(r, q, L) > 1.0;
        if (!clear) continue;
        out.positions.push_back(r);
        out.velocities.push_back({gauss(random), gauss(random), gauss(random)});
    }
    return out;
}

// Every collision possible from the state at `now`, by brute force: each free pair and each
// sphere with each bead in all nine images across x and z, and the flat walls.
struct Candidate {
    double time;
    ChannelStep::Kind kind;
    int sphere, partner;
};

std::vector<Candidate> brute_force(const Channel& sim, double now) {
    const auto& scene = sim.scene();
    const double L = scene.length;
    const Vec3 gravity{scene.gravity, 0.0, 0.0};
    std::vector<Candidate> out;
    for (int i = 0; i < sim.size(); ++i) {
        const Vec3 ri = sim.position_at(i, now), vi = sim.velocity_at(i, now);
        for (int sx = -1; sx <= 1; ++sx)
            for (int sz = -1; sz <= 1; ++sz) {
                const Vec3 shift{sx * L, 0.0, sz * L};
                for (int j = i + 1; j < sim.size(); ++j) {
                    const double t = edmd::predict_collision(sim.position_at(j, now) + shift - ri,
                                                             sim.velocity_at(j, now) - vi);
                    if (std::isfinite(t)) out.push_back({now + t, ChannelStep::pair, i, j});
                }
                for (std::size_t b = 0; b < scene.beads.size(); ++b) {
                    const double t = edmd::predict_fixed_contact(ri - (scene.beads[b] + shift), vi, gravity, edmd::never);
                    if (std::isfinite(t)) out.push_back({now + t, ChannelStep::bead, i, static_cast<int>(b)});
                }
            }
        if (vi.y < 0.0) out.push_back({now + std::max(0.0, (ri.y - 0.5) / -vi.y), ChannelStep::plate, i, -1});
        if (vi.y > 0.0)
            out.push_back({now + std::max(0.0, (scene.width - 0.5 - ri.y) / vi.y), ChannelStep::wall, i, -1});
    }
    return out;
}

bool is_collision(ChannelStep::Kind kind) {
    return kind == ChannelStep::pair || kind == ChannelStep::bead || kind == ChannelStep::plate ||
           kind == ChannelStep::wall;
}

// Runs `collisions` collisions; before each, the brute force's earliest collision must be the
// one the engine then makes, at the same time (1e-9 τ: round-off of predictions made at
// different instants along the same flights).
void check_against_brute_force(const RandomChannel& start, double restitution, int collisions) {
    edmd::CollisionRule rule;
    rule.restitution = restitution;
    Channel sim(start.scene, rule, start.positions, start.velocities);
    int kinds_seen[6] = {};
    for (int c = 0; c < collisions; ++c) {
        const double now = sim.time();
        const std::vector<Candidate> candidates = brute_force(sim, now);
        ASSERT_FALSE(candidates.empty());
        double earliest = edmd::never;
        for (const Candidate& k : candidates) earliest = std::min(earliest, k.time);
        ChannelStep done{};
        do done = sim.step();
        while (!is_collision(done.kind));
        ++kinds_seen[done.kind];
        ASSERT_NEAR(done.time, earliest, 1e-9) << "collision " << c << " at t = " << now;
        bool listed = false;
        for (const Candidate& k : candidates) {
            const bool same = k.kind == done.kind &&
                              ((k.sphere == done.sphere && k.partner == done.partner) ||
                               (k.kind == ChannelStep::pair && k.sphere == done.partner && k.partner == done.sphere));
            listed = listed || (same && std::fabs(k.time - earliest) < 1e-9);
        }
        ASSERT_TRUE(listed) << "collision " << c << ": the engine's partners are not the brute force's";
    }
    EXPECT_EQ(sim.counters().overlaps, 0);
    // Every kind of collision was met, so each was checked.
    EXPECT_GT(kinds_seen[ChannelStep::pair], 0);
    EXPECT_GT(kinds_seen[ChannelStep::bead], 0);
    EXPECT_GT(kinds_seen[ChannelStep::plate] + kinds_seen[ChannelStep::wall], 0);
}

// The cell lists' invariant after every event of a random channel under strong gravity: each
// sphere lies in the cell it is filed in (1e-9 d: the round-off of a crossing at the face).
TEST(Channel, EverySphereStaysInTheCellItIsFiledIn) {
    const RandomChannel start = random_channel(7, 4.0, 5.0, 14, 30, 5.0);
    edmd::CollisionRule rule;
    rule.restitution = 0.9;
    Channel sim(start.scene, rule, start.positions, start.velocities);
    for (int step = 0; step < 20000; ++step) {
        sim.step();
        for (int i = 0; i < sim.size(); ++i) ASSERT_TRUE(sim.in_own_cell(i, sim.time(), 1e-9)) << "sphere " << i << ", step " << step;
    }
}

TEST(Channel, EveryCollisionIsTheBruteForcesUnderGravity) {
    check_against_brute_force(random_channel(1, 4.0, 5.0, 14, 30, 1.0), 0.9, 3000);
}

TEST(Channel, EveryCollisionIsTheBruteForcesUnderStrongGravityInANarrowChannel) {
    // Gravity 20 d/τ²: the flights bend within a cell, and many spheres graze the beads.
    check_against_brute_force(random_channel(2, 3.0, 3.5, 8, 8, 20.0), 0.8, 3000);
}

TEST(Channel, EveryCollisionIsTheBruteForcesWithoutGravity) {
    check_against_brute_force(random_channel(3, 5.0, 4.0, 20, 30, 0.0), 1.0, 3000);
}

// E(t) − E(t0) = W_gravity − D and P(t) − P(t0) = N g t e_x − Σ impulses of the walls, both to
// round-off: every joule and every unit of momentum is booked.
TEST(Channel, EnergyAndMomentumBalancesCloseToRoundOff) {
    const RandomChannel start = random_channel(4, 5.0, 6.0, 22, 60, 2.0);
    edmd::CollisionRule rule;
    rule.restitution = 0.85;
    Channel sim(start.scene, rule, start.positions, start.velocities);
    sim.run_collisions(2000);
    sim.begin_averaging();
    const double t0 = sim.time(), e0 = sim.kinetic_energy_at(t0);
    const Vec3 p0 = sim.momentum_at(t0);
    sim.run_collisions(50000);
    const double t = sim.time() + 0.01;  // inside a flight: the sums are completed to it
    const edmd::ChannelSums sums = sim.sums_at(t);
    ASSERT_GT(sums.dissipated, 0.0);
    ASSERT_GT(sums.gravity_work, 0.0);
    const double energy_error = sim.kinetic_energy_at(t) - e0 - (sums.gravity_work - sums.dissipated);
    EXPECT_LT(std::fabs(energy_error), 1e-10 * (e0 + sums.gravity_work + sums.dissipated));
    const Vec3 weight_impulse{sim.size() * start.scene.gravity * (t - t0), 0.0, 0.0};
    const Vec3 p = sim.momentum_at(t);
    const Vec3 booked = weight_impulse - sums.bead_impulse - sums.plate_impulse - sums.wall_impulse;
    const double scale = edmd::norm(weight_impulse) + std::fabs(sums.plate_impulse.y) + std::fabs(sums.wall_impulse.y);
    for (int a = 0; a < 3; ++a) EXPECT_LT(std::fabs(p[a] - p0[a] - booked[a]), 1e-10 * scale) << "axis " << a;
    EXPECT_EQ(sums.plate_impulse.x, 0.0);  // flat smooth walls take no momentum along the flow
    EXPECT_EQ(sums.wall_impulse.x, 0.0);
}

// A start whose spheres overlap a bead or each other is refused: a pair that starts inside each
// other and recedes would pass through unseen.
TEST(Channel, AnOverlappingStartIsRefused) {
    edmd::ChannelScene scene;
    scene.length = 4.0;
    scene.width = 4.0;
    scene.gravity = 1.0;
    scene.beads = {{1.0, 0.5, 1.0}};
    const edmd::CollisionRule rule;
    EXPECT_THROW(Channel(scene, rule, {{1.2, 1.3, 1.0}}, {{0, 0, 0}}), edmd::SimulationError);  // 0.82 d from the bead
    EXPECT_THROW(Channel(scene, rule, {{2.0, 2.0, 2.0}, {2.5, 2.0, 2.0}}, {{0, 0, 0}, {0, 0, 0}}), edmd::SimulationError);
    EXPECT_THROW(Channel(scene, rule, {{3.9, 2.0, 2.0}, {0.3, 2.0, 2.0}}, {{0, 0, 0}, {0, 0, 0}}), edmd::SimulationError);  // across x
    EXPECT_NO_THROW(Channel(scene, rule, {{1.0, 1.5, 1.0}, {3.0, 2.0, 3.0}}, {{0, 0, 0}, {0, 0, 0}}));
}

// The TC model (Luding & McNamara): within tc_time of a sphere's previous collision its collisions
// are elastic. With a TC time longer than the run, only each sphere's first collision dissipates:
// once all have collided, the dissipated energy stops growing, bit for bit.
TEST(Channel, WithinTheTcTimeCollisionsAreElastic) {
    const RandomChannel start = random_channel(6, 4.0, 5.0, 14, 30, 1.0);
    edmd::CollisionRule rule;
    rule.restitution = 0.5;
    rule.tc_time = 1e9;
    Channel sim(start.scene, rule, start.positions, start.velocities);
    sim.begin_averaging();
    sim.run_collisions(3000);
    const double early = sim.sums_at(sim.time()).dissipated;
    sim.run_collisions(20000);
    EXPECT_GT(early, 0.0);
    EXPECT_EQ(sim.sums_at(sim.time()).dissipated, early);
    rule.tc_time = 0.0;  // without it every collision dissipates
    Channel plain(start.scene, rule, start.positions, start.velocities);
    plain.begin_averaging();
    plain.run_collisions(3000);
    const double plain_early = plain.sums_at(plain.time()).dissipated;
    plain.run_collisions(100);
    EXPECT_GT(plain.sums_at(plain.time()).dissipated, plain_early);
}

// A sphere that turns round just inside a cell face it has crossed by round-off (a review's case):
// left a few ulp past the +x face of its new cell with v_x ~ -1e-7, its parabola never comes back
// to the face, so the crossing is now; before the fix it kept the cell it had left for ever,
// missed every collision beyond it and ran out of events.
TEST(Channel, ASphereLeftPastAFaceByRoundOffCrossesIt) {
    edmd::ChannelScene scene;
    scene.length = 10.473757973717033;
    scene.width = 4.0;
    scene.gravity = 4.5568217073930919;
    const edmd::CollisionRule rule;
    Channel sim(scene, rule, {{10.126836994984393, 2.0, 0.5236}, {1.0, 2.0, 2.5}},
                {{-2.5265976025566776, 0.0, 0.0}, {0.0, 0.0, 0.7}});
    while (sim.time() < 5.01) sim.step();
    const Vec3 r = sim.position_at(0, sim.time());
    EXPECT_GE(r.x, -1e-9);
    EXPECT_LT(r.x, scene.length + 1e-9);
    EXPECT_GT(sim.image(0)[0], 0);  // it has gone round the box along the flow
}

TEST(Channel, ASavedStateContinuesBitForBit) {
    const RandomChannel start = random_channel(5, 4.0, 5.0, 14, 30, 1.0);
    edmd::CollisionRule rule;
    rule.restitution = 0.9;
    Channel straight(start.scene, rule, start.positions, start.velocities);
    straight.run_collisions(5000);
    edmd::StateWriter out;
    straight.save(out);
    Channel resumed(start.scene, rule, start.positions, start.velocities);
    edmd::StateReader in(out.bytes());
    resumed.restore(in);
    EXPECT_TRUE(in.done());
    straight.run_collisions(5000);
    resumed.run_collisions(5000);
    ASSERT_EQ(straight.time(), resumed.time());
    for (int i = 0; i < straight.size(); ++i) {
        const Vec3 a = straight.continuous_position_at(i, straight.time()), b = resumed.continuous_position_at(i, straight.time());
        for (int k = 0; k < 3; ++k) ASSERT_EQ(a[k], b[k]) << "sphere " << i;
    }
}

}  // namespace

namespace {

// The driven steady state of a small rough channel (N = 500 in the start's box, L = 7.6 d, e = 0.9,
// g = 1): over blocks of production the rough wall's shear force carries the weight and gravity's
// power is dissipated. Each is compared per block (10 blocks of 10 tau, the flow settled in the
// 60 tau before); the tolerance is four standard errors of the block mean, and the error itself
// must be small (under 5 %), so that the test can tell a missing term.
TEST(ChannelSteadyState, TheRoughWallCarriesTheWeightAndDissipationBalancesGravitysWork) {
    const edmd::RunConfig config = edmd::parse_config(
        "[system]\nparticles = 500\npacking_fraction = 0.59\nstart = \"compressed\"\n"
        "[dynamics]\nrestitution = 0.9\n[run]\nseed = 19\nequilibration = 2500\nproduction = 4000\n"
        "[sample]\ncorrelator = \"off\"\nthermo_interval = 0.25\nsnapshot_interval = 1e9\n"
        "[scene]\ngeometry = \"channel\"\ngravity = 1.0\n",
        "steady.toml");
    const edmd::RunResult run = edmd::execute_run(config);
    ASSERT_TRUE(run.channel.has_value());
    const edmd::ChannelRecord& record = *run.channel;
    const double weight = static_cast<double>(record.kept.size()) * config.gravity;
    const std::size_t records = record.times.size(), blocks = 10;
    ASSERT_GT(records, 100u);
    std::vector<double> force, power_ratio;
    for (std::size_t k = 0; k < blocks; ++k) {
        const std::size_t i = k * (records - 1) / blocks, j = (k + 1) * (records - 1) / blocks;
        const edmd::ChannelSums &a = record.sums[i], &b = record.sums[j];
        force.push_back((b.bead_impulse.x - a.bead_impulse.x) / (record.times[j] - record.times[i]) / weight);
        power_ratio.push_back((b.dissipated - a.dissipated) / (b.gravity_work - a.gravity_work));
    }
    auto mean_error = [](const std::vector<double>& v) {
        double mean = 0.0, squares = 0.0;
        for (const double x : v) mean += x / static_cast<double>(v.size());
        for (const double x : v) squares += (x - mean) * (x - mean);
        return std::pair{mean, std::sqrt(squares / static_cast<double>(v.size() - 1) / static_cast<double>(v.size()))};
    };
    const auto [f, f_err] = mean_error(force);
    const auto [p, p_err] = mean_error(power_ratio);
    EXPECT_LT(f_err, 0.05);
    EXPECT_LT(p_err, 0.05);
    EXPECT_NEAR(f, 1.0, 4.0 * f_err) << "wall force / weight";
    EXPECT_NEAR(p, 1.0, 4.0 * p_err) << "dissipation / gravity's work";
    EXPECT_EQ(run.counters.overlaps, 0);
}

}  // namespace

namespace {

// A channel run stopped in production and resumed from its checkpoint is the uninterrupted run,
// bit for bit: its balance records, its camera and its final state.
TEST(ChannelRun, AStoppedAndResumedRunIsTheUninterruptedOne) {
    const std::string text =
        "[system]\nparticles = 500\npacking_fraction = 0.59\nstart = \"compressed\"\n"
        "[dynamics]\nrestitution = 0.9\n[run]\nseed = 23\nequilibration = 300\nproduction = 400\n"
        "checkpoint_interval = 0\n[sample]\ncorrelator = \"off\"\nthermo_interval = 0.05\nsnapshot_interval = 1e9\n"
        "camera_frames = 40\ncamera_interval = 0.02\ncamera_noise = 0.05\n[scene]\ngeometry = \"channel\"\n";
    const edmd::RunConfig config = edmd::parse_config(text, "resume.toml");
    const edmd::RunResult straight = edmd::execute_run(config);

    char pattern[] = "/tmp/edsim_channel_resume_XXXXXX";
    ASSERT_NE(mkdtemp(pattern), nullptr);
    const std::string checkpoint = std::string(pattern) + "/run.h5.checkpoint";
    volatile int stop = 0;
    const std::int64_t into_production = config.equilibration_collisions() + (1 << 16);
    edmd::CheckpointPolicy policy{checkpoint, false, &stop};
    const auto stop_in_production = [&](std::int64_t done, std::int64_t, double) {
        if (done >= into_production) stop = 1;
    };
    EXPECT_THROW(edmd::execute_run(config, stop_in_production, policy), edmd::Interrupted);
    stop = 0;
    policy.resume = true;
    const edmd::RunResult resumed = edmd::execute_run(config, {}, policy);
    std::filesystem::remove_all(pattern);

    ASSERT_TRUE(straight.channel && resumed.channel);
    const edmd::ChannelRecord &a = *straight.channel, &b = *resumed.channel;
    ASSERT_EQ(a.times, b.times);
    ASSERT_EQ(a.kinetic_energy, b.kinetic_energy);
    for (std::size_t k = 0; k < a.sums.size(); ++k) {
        ASSERT_EQ(a.sums[k].dissipated, b.sums[k].dissipated) << k;
        ASSERT_EQ(a.sums[k].gravity_work, b.sums[k].gravity_work) << k;
        ASSERT_EQ(a.sums[k].bead_impulse.x, b.sums[k].bead_impulse.x) << k;
    }
    ASSERT_EQ(straight.camera.times, resumed.camera.times);
    ASSERT_EQ(straight.camera.positions.size(), resumed.camera.positions.size());
    for (std::size_t k = 0; k < straight.camera.positions.size(); ++k)
        for (int axis = 0; axis < 3; ++axis)
            ASSERT_EQ(straight.camera.positions[k][axis], resumed.camera.positions[k][axis]) << k;
    ASSERT_EQ(straight.final.positions.size(), resumed.final.positions.size());
    for (std::size_t i = 0; i < straight.final.positions.size(); ++i)
        for (int axis = 0; axis < 3; ++axis) ASSERT_EQ(straight.final.positions[i][axis], resumed.final.positions[i][axis]);
    EXPECT_EQ(straight.counters.collisions, resumed.counters.collisions);
}

}  // namespace
