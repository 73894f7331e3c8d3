// The disordered start: random positions grown to the target packing fraction (Lubachevsky–
// Stillinger). It must reach φ exactly (the box is the run's), leave no pair closer than 1 d, be
// disordered by the global Q6 (FCC 0.575; a fluid of 500 spheres gives about 0.05), and hand the
// engine a state it runs from without overlaps.
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <gtest/gtest.h>

#include <cmath>

#include "compressed_start.hpp"
#include "helpers.hpp"
#include "initial_state.hpp"
#include "order.hpp"

namespace {

double closest_pair(const std::vector<edmd::Vec3>& r, double L) {
    double closest = INFINITY;
    for (std::size_t i = 0; i < r.size(); ++i)
        for (std::size_t j = i + 1; j < r.size(); ++j) {
            edmd::Vec3 d = r[i] - r[j];
            for (int a = 0; a < 3; ++a) d[a] -= L * std::nearbyint(d[a] / L);
            closest = std::min(closest, edmd::norm(d));
        }
    return closest;
}

std::vector<double> flat(const std::vector<edmd::Vec3>& r) {
    std::vector<double> xyz;
    for (const auto& p : r) xyz.insert(xyz.end(), {p.x, p.y, p.z});
    return xyz;
}

std::vector<analysis::Point> as_points(const std::vector<edmd::Vec3>& r) {
    std::vector<analysis::Point> points;
    for (const auto& p : r) points.push_back({p.x, p.y, p.z});
    return points;
}

double global_q6(const std::vector<edmd::Vec3>& r, double L) { return analysis::steinhardt_q6(as_points(r), {L, 0.0}); }

}  // namespace

TEST(CompressedStart, ReachesTheTargetWithoutOverlapAndIsDisordered) {
    for (const double phi : {0.56, 0.59}) {
        auto config = test::make_config(500, phi, 1.0, 0.0, 7);
        config.start = "compressed";
        const double L = config.box_length();
        const edmd::InitialState state = edmd::make_initial_state(config);
        ASSERT_EQ(state.positions.size(), 500u);
        // φ is the config's by construction (the spheres grow to d = 1 in the run's box); what the
        // growth must deliver is that every pair ended at least 1 d apart (the last 1e-9 is margin).
        const double closest = closest_pair(state.positions, L);
        EXPECT_GE(closest, 1.0) << "phi " << phi;
        EXPECT_LT(closest, 1.001) << "at these densities the closest pair nearly touches";
        for (const auto& p : state.positions)
            for (int a = 0; a < 3; ++a) {
                EXPECT_GE(p[a], 0.0);
                EXPECT_LT(p[a], L);
            }
        const double q6 = global_q6(state.positions, L);
        EXPECT_LT(q6, 0.15) << "phi " << phi << ": Q6 = " << q6 << " (FCC 0.575)";
        edmd::Vec3 momentum;
        double sum2 = 0.0;
        for (const auto& v : state.velocities) {
            momentum += v;
            sum2 += edmd::dot(v, v);
        }
        EXPECT_LT(edmd::norm(momentum), 1e-12);
        EXPECT_NEAR(sum2 / (3.0 * 499), 1.0, 1e-12);
        std::printf("compressed start phi %.2f: closest pair %.12f d, Q6 = %.3f\n", phi, closest, q6);

        // The engine runs on from it: 200 collisions per sphere, overlaps at round-off only.
        auto sim = test::make_simulation(config);
        sim.run_collisions(200LL * 500);
        EXPECT_LT(sim.counters().max_overlap, 1e-12) << "phi " << phi;
    }
}

TEST(CompressedStart, SameSeedSameStateOtherSeedOtherState) {
    auto config = test::make_config(108, 0.5, 1.0, 0.0, 3);
    config.start = "compressed";
    const auto a = edmd::make_initial_state(config), b = edmd::make_initial_state(config);
    config.seed = 4;
    const auto c = edmd::make_initial_state(config);
    for (std::size_t i = 0; i < a.positions.size(); ++i) {
        EXPECT_EQ(a.positions[i].x, b.positions[i].x);
        EXPECT_EQ(a.velocities[i].z, b.velocities[i].z);
    }
    EXPECT_NE(a.positions[0].x, c.positions[0].x);
}

// ten Wolde–Frenkel solid-like spheres (a solid bond: q6 vectors' dot product > 0.7; a solid
// sphere: at least 7 of them) tell a dense fluid from a crystal where the global Q6 is only a
// mean: the compressed fluid at phi = 0.56 holds almost no solid spheres, the FCC lattice at
// the same density with every sphere displaced by 0.05 d (thermal-like noise) holds nearly only
// solid ones. The bounds, 2 % and 90 %, are far from both (measured: 0 of 500 and 500 of 500);
// a rule that counts a sphere solid with 3 bonds instead of 7 reads 6 % of the fluid as solid.
TEST(CompressedStart, HoldsNoSolidLikeSpheresWhereADisplacedLatticeIsSolid) {
    auto config = test::make_config(500, 0.56, 1.0, 0.0, 7);
    config.start = "compressed";
    const double L = config.box_length();
    const edmd::InitialState fluid = edmd::make_initial_state(config);
    const double fluid_fraction = common::solid_fraction(flat(fluid.positions), {L, 0.0});
    config.start = "fcc";
    edmd::InitialState lattice = edmd::make_initial_state(config);
    gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 11);
    for (auto& p : lattice.positions)
        for (int a = 0; a < 3; ++a) p[a] = std::fmod(p[a] + gsl_ran_gaussian(rng, 0.05 / std::sqrt(3.0)) + L, L);
    gsl_rng_free(rng);
    const double lattice_fraction = common::solid_fraction(flat(lattice.positions), {L, 0.0});
    std::printf("solid-like fraction: compressed fluid %.4f, displaced FCC %.4f\n", fluid_fraction, lattice_fraction);
    EXPECT_LT(fluid_fraction, 0.02);
    EXPECT_GT(lattice_fraction, 0.9);
}
