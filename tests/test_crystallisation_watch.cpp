// The crystallisation watch (engine/crystallisation_watch.hpp): which instants edsim records the
// solid fraction at, that each record is the solid fraction of the state at its instant, and that
// watching leaves the trajectory alone bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <set>
#include <utility>

#include "crystallisation.hpp"
#include "helpers.hpp"
#include "run.hpp"
#include "solid_order.hpp"

namespace {

using Instant = std::pair<double, std::int64_t>;  // (time, collisions)

bool has_record(const std::vector<edmd::SolidFractionRecord>& series, double time, std::int64_t collisions,
                double* value = nullptr) {
    for (const auto& r : series)
        if (r.time == time && r.collisions == collisions) {
            if (value) *value = r.value;
            return true;
        }
    return false;
}

}  // namespace

TEST(CrystallisationWatch, RecordsTheStartProductionEverySnapshotEveryBlockEndAndTheEnd) {
    // The FCC start at phi = 0.5 (a superheated crystal that holds for this long), 4 blocks.
    auto config = test::make_config(500, 0.5, 1.0, 0.0, 3);
    config.equilibration = 100;
    config.production = 400;
    config.blocks = 4;
    config.snapshot_interval = 2.0;
    config.correlator = "off";
    const edmd::RunResult run = edmd::execute_run(config);
    const double L = config.box_length();
    const auto& series = run.solid_fraction;
    ASSERT_GE(series.size(), 3u);

    // In time order, one record per instant.
    for (std::size_t k = 1; k < series.size(); ++k)
        EXPECT_LT(Instant(series[k - 1].time, series[k - 1].collisions), Instant(series[k].time, series[k].collisions))
            << "record " << k;

    // The start: the perfect lattice, every sphere solid.
    EXPECT_EQ(series.front().time, 0.0);
    EXPECT_EQ(series.front().collisions, 0);
    const edmd::InitialState start = edmd::make_initial_state(config);
    EXPECT_EQ(series.front().value, edmd::solid_fraction_of(start.positions, L, 0.0));
    EXPECT_EQ(series.front().value, 1.0);

    std::set<Instant> expected = {
        {0.0, 0}, {run.production_start.time, run.production_start.collisions}, {run.final.time, run.final.collisions}};
    EXPECT_EQ(run.production_start.collisions, run.equilibration_collisions);
    EXPECT_TRUE(has_record(series, run.production_start.time, run.production_start.collisions)) << "production start";

    // Every snapshot, with the solid fraction of its stored positions.
    ASSERT_GE(run.frames.size(), 3u);
    for (const edmd::Snapshot& s : run.frames) {
        double value = -1.0;
        EXPECT_TRUE(has_record(series, s.time, s.collisions, &value)) << "snapshot at " << s.time;
        EXPECT_EQ(value, edmd::solid_fraction_of(s.positions, L, s.offset)) << "snapshot at " << s.time;
        expected.insert({s.time, s.collisions});
    }

    // Every block's end: the collision after which run.cpp's block index, done * blocks /
    // production_collisions, passes the block; the last one is the final state.
    ASSERT_EQ(run.solid_fraction_blocks.size(), 4u);
    const std::int64_t first = run.production_start.collisions, P = run.production_collisions;
    for (std::size_t b = 0; b < 4; ++b) {
        const edmd::SolidFractionRecord& r = run.solid_fraction_blocks[b];
        const std::int64_t done = r.collisions - first;
        EXPECT_EQ(done * 4 / P, static_cast<std::int64_t>(b + 1)) << "block " << b;
        EXPECT_EQ((done - 1) * 4 / P, static_cast<std::int64_t>(b)) << "block " << b << " ended a collision late";
        double value = -1.0;
        EXPECT_TRUE(has_record(series, r.time, r.collisions, &value)) << "block " << b;
        EXPECT_EQ(value, r.value);
        expected.insert({r.time, r.collisions});
    }
    EXPECT_EQ(run.solid_fraction_blocks.back().time, run.final.time);
    EXPECT_EQ(run.solid_fraction_blocks.back().collisions, run.final.collisions);
    EXPECT_EQ(series.back().value, edmd::solid_fraction_of(run.final.positions, L, run.final.offset));

    // And nothing else.
    EXPECT_EQ(series.size(), expected.size());

    // The crystal reads crystalline from t = 0 on (FCC of 500 at phi = 0.5: 1 at the start, 0.64 .. 0.91
    // once it vibrates, measured over 1000 collisions per sphere; the threshold is 0.1).
    analysis::SolidFractionSeries s;
    s.present = true;
    s.production_start = run.equilibration_collisions;
    for (const auto& r : series) {
        s.step.push_back(r.collisions);
        s.time.push_back(r.time);
        s.value.push_back(r.value);
    }
    const analysis::Crystallisation c = analysis::crystallisation(s);
    EXPECT_EQ(c.crystallised_at, 0.0);
    EXPECT_GT(c.production_max, analysis::crystallised_solid_fraction);
}

TEST(CrystallisationWatch, WatchingOftenOrRarelyGivesTheSameTrajectoryBitForBit) {
    // Sheared, so that the watch reads positions extrapolated across the Lees–Edwards boundary:
    // a record every 0.05 tau and 50 blocks against one snapshot and one block.
    auto config = test::make_config(256, 0.45, 0.9, 1.0, 66);
    config.equilibration = 0;  // production from the lattice on: the first snapshots are partly solid
    config.production = 300;
    config.correlator = "off";
    config.snapshot_interval = 1000.0;
    config.blocks = 1;
    const edmd::RunResult rarely = edmd::execute_run(config);
    config.snapshot_interval = 0.05;
    config.blocks = 50;
    const edmd::RunResult often = edmd::execute_run(config);
    EXPECT_LE(rarely.solid_fraction.size(), 4u);
    EXPECT_GT(often.solid_fraction.size(), 100u);
    ASSERT_EQ(rarely.final.positions.size(), often.final.positions.size());
    for (std::size_t i = 0; i < rarely.final.positions.size(); ++i) {
        ASSERT_EQ(std::memcmp(&rarely.final.positions[i], &often.final.positions[i], sizeof(edmd::Vec3)), 0) << i;
        ASSERT_EQ(std::memcmp(&rarely.final.velocities[i], &often.final.velocities[i], sizeof(edmd::Vec3)), 0) << i;
    }
    EXPECT_EQ(rarely.counters.collisions, often.counters.collisions);
    EXPECT_EQ(rarely.final.time, often.final.time);
    EXPECT_EQ(rarely.solid_fraction.back().value, often.solid_fraction.back().value);
    // Each snapshot's record is that of its positions in the sheared box, the offset of its time
    // applied across y (the melting lattice is still mostly solid in the first snapshots).
    const double L = config.box_length();
    double most = 0.0;
    for (const edmd::Snapshot& s : often.frames) {
        double value = -1.0;
        ASSERT_TRUE(has_record(often.solid_fraction, s.time, s.collisions, &value));
        EXPECT_EQ(value, edmd::solid_fraction_of(s.positions, L, s.offset)) << "snapshot at " << s.time;
        if (s.time > 0.0) most = std::max(most, value);  // (at t = 0 the offset is 0)
    }
    EXPECT_GT(most, 0.5) << "no sheared snapshot with solid spheres: the offset would go unchecked";
}

TEST(CrystallisationWatch, FewerCollisionsThanBlocksEndSeveralBlocksAtOnce) {
    // 32 spheres, 2 collisions per sphere of production = 64 collisions in 100 blocks: most
    // collisions end one or two blocks, and every block still gets its record, in order.
    auto config = test::make_config(32, 0.3, 1.0, 0.0, 4);
    config.equilibration = 1;
    config.production = 2;
    config.blocks = 100;
    config.correlator = "off";
    const edmd::RunResult run = edmd::execute_run(config);
    ASSERT_EQ(run.solid_fraction_blocks.size(), 100u);
    for (std::size_t b = 1; b < 100; ++b)
        EXPECT_LE(run.solid_fraction_blocks[b - 1].collisions, run.solid_fraction_blocks[b].collisions);
    EXPECT_EQ(run.solid_fraction_blocks.back().collisions, run.final.collisions);
}
