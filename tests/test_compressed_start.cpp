// The disordered start: random positions grown to the target packing fraction (Lubachevsky–
// Stillinger). It must reach φ exactly (the box is the run's), leave no pair closer than 1 d, be
// disordered by the global Q6 (FCC 0.575; a fluid of 500 spheres gives about 0.05), and hand the
// engine a state it runs from without overlaps.
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <gtest/gtest.h>

#include <cmath>

#include "compressed_start.hpp"
#include "growth_oracle.hpp"
#include "helpers.hpp"
#include "initial_state.hpp"
#include "order.hpp"

namespace {

// The closest pair by brute force (small N).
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

// The closest pair of a large system: centres binned in cubes at least 1.1 d wide (so any pair
// closer than 1.1 d sits in neighbouring cubes), each pair within the 27 cubes looked at once.
// Returns 1.1 when no pair is closer.
double closest_pair_binned(const std::vector<edmd::Vec3>& r, double L) {
    const int n = static_cast<int>(L / 1.1);
    const double w = L / n;
    std::vector<std::vector<int>> bins(static_cast<std::size_t>(n) * n * n);
    auto bin_of = [&](int x, int y, int z) -> std::vector<int>& {
        return bins[static_cast<std::size_t>(((z + n) % n * n + (y + n) % n) * n + (x + n) % n)];
    };
    for (int i = 0; i < static_cast<int>(r.size()); ++i)
        bin_of(static_cast<int>(r[i].x / w), static_cast<int>(r[i].y / w), static_cast<int>(r[i].z / w)).push_back(i);
    double closest = 1.1;
    for (int i = 0; i < static_cast<int>(r.size()); ++i) {
        const int x = static_cast<int>(r[i].x / w), y = static_cast<int>(r[i].y / w), z = static_cast<int>(r[i].z / w);
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    for (const int j : bin_of(x + dx, y + dy, z + dz)) {
                        if (j <= i) continue;
                        edmd::Vec3 d = r[i] - r[j];
                        for (int a = 0; a < 3; ++a) d[a] -= L * std::nearbyint(d[a] / L);
                        closest = std::min(closest, edmd::norm(d));
                    }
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

// The cell-list growth against the brute-force one (tests/growth_oracle.hpp) from the same random
// start: the same collisions in the same order, so the same count and the same positions up to the
// round-off that the two ways of taking an image leave (amplified by the chaos of a few hundred
// collisions: measured 1e-14 to 1e-13 d). The fast growth (0.5 d/τ) heats the spheres past the 25 %
// rescaling threshold several times, so the rescaling is compared too. Two box sizes: 20 spheres
// at φ = 0.5 have 2 cells per side (the nearest-image path), 150 have 5 (the cell-shift path).
TEST(CompressedStart, CellListGrowthFollowsTheBruteForceGrowth) {
    for (const int n : {20, 150}) {
        const double phi0 = 0.25, phi = 0.50, box = std::cbrt(n * M_PI / (6.0 * phi));
        const double sigma0 = std::cbrt(phi0 / phi);
        gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
        gsl_rng_set(rng, 5);
        std::vector<edmd::Vec3> r, v;
        while (static_cast<int>(r.size()) < n) {  // random sequential addition at sigma0
            const edmd::Vec3 p{box * gsl_rng_uniform(rng), box * gsl_rng_uniform(rng), box * gsl_rng_uniform(rng)};
            bool free = true;
            for (const auto& q : r) {
                edmd::Vec3 d = p - q;
                for (int a = 0; a < 3; ++a) d[a] -= box * std::nearbyint(d[a] / box);
                free = free && edmd::norm(d) >= sigma0;
            }
            if (free) r.push_back(p);
        }
        for (int i = 0; i < n; ++i)
            v.push_back({gsl_ran_gaussian(rng, 1.0), gsl_ran_gaussian(rng, 1.0), gsl_ran_gaussian(rng, 1.0)});
        gsl_rng_free(rng);
        const double rate = 0.5, temperature = 1.0;
        const auto fast = edmd::grow_spheres(r, v, box, sigma0, rate, 1.0, temperature, 1000000);
        const auto oracle = test::grow_by_brute_force(r, v, box, sigma0, rate, 1.0, temperature);
        ASSERT_GT(oracle.collisions, 5 * n) << "the comparison needs a few collisions per sphere";
        EXPECT_EQ(fast.collisions, oracle.collisions) << "N = " << n;
        double worst = 0.0;
        for (int i = 0; i < n; ++i) {
            edmd::Vec3 d = fast.positions[i] - oracle.positions[i];
            for (int a = 0; a < 3; ++a) d[a] -= box * std::nearbyint(d[a] / box);
            worst = std::max(worst, edmd::norm(d));
        }
        EXPECT_LT(worst, 1e-9) << "N = " << n << ", " << oracle.collisions << " collisions";
        std::printf("N = %d: %lld collisions, largest position difference %.2g d\n", n,
                    static_cast<long long>(oracle.collisions), worst);
    }
}

// Large systems (the start's N cap is gone): every gap open, no order. The bounds: a fluid of N
// spheres has Q6 ≈ 0.6/√N... measured 0.01 at N = 4000 and 0.007 at 32000 (FCC: 0.575), so
// Q6 ≤ 0.06 from N = 4000 and < 0.02 from 32000 (the bar) leave room for seeds, while a
// packing that orders even locally (a few per cent of spheres solid-like) breaks them. Also the
// determinism of the start at N = 4000.
TEST(CompressedStart, LargeSystemsAreDisorderedWithEveryGapOpen) {
    struct Case {
        int n;
        double phi, q6_bound;
    };
    for (const Case c : {Case{4000, 0.59, 0.06}, Case{32000, 0.59, 0.02}, Case{256000, 0.50, 0.02}}) {
        auto config = test::make_config(c.n, c.phi, 1.0, 0.0, 3);
        config.start = "compressed";
        const double L = config.box_length();
        const edmd::InitialState state = edmd::make_initial_state(config);
        ASSERT_EQ(state.positions.size(), static_cast<std::size_t>(c.n));
        const double closest = closest_pair_binned(state.positions, L);
        EXPECT_GE(closest, 1.0) << "N = " << c.n;
        for (const auto& p : state.positions)
            for (int a = 0; a < 3; ++a) ASSERT_TRUE(p[a] >= 0.0 && p[a] < L) << "N = " << c.n;
        const double q6 = global_q6(state.positions, L);
        EXPECT_LT(q6, c.q6_bound) << "N = " << c.n << " phi " << c.phi;
        std::printf("N = %d, phi %.2f: closest pair %.9f d, Q6 = %.4f\n", c.n, c.phi, closest, q6);
        if (c.n == 4000) {
            const edmd::InitialState again = edmd::make_initial_state(config);
            for (int i = 0; i < c.n; ++i) ASSERT_EQ(again.positions[i].x, state.positions[i].x) << "sphere " << i;
        }
    }
}
