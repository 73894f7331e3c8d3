// common/solid_order: the Y_6m kernel against GSL, the cell-list bonds and solid-like spheres against
// the brute-force oracle bit for bit (fluid, FCC, displaced FCC, sheared boxes, boxes of one and of
// three cells a side), and the two readings the crystallisation watch rests on: a displaced FCC
// lattice is solid, random spheres are not.
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_sf_legendre.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "crystallisation.hpp"
#include "solid_order.hpp"
#include "solid_order_oracle.hpp"

namespace {

// An FCC lattice of k³ cubic cells of edge a, [4k³][3].
std::vector<double> fcc(int k, double a) {
    std::vector<double> out;
    const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
    for (int x = 0; x < k; ++x)
        for (int y = 0; y < k; ++y)
            for (int z = 0; z < k; ++z)
                for (const auto& b : basis) out.insert(out.end(), {a * (x + b[0]), a * (y + b[1]), a * (z + b[2])});
    return out;
}

// The FCC cell edge at packing fraction phi: 4 spheres of volume π/6 per a³.
double fcc_edge(double phi) {
    return std::cbrt(4.0 * std::numbers::pi / (6.0 * phi));
}

// Every coordinate moved by a Gaussian of rms `rms` / √3 per axis (rms `rms` in all), not wrapped
// back into the box: the routine must take coordinates anywhere.
std::vector<double> displaced(std::vector<double> xyz, double rms, unsigned seed) {
    gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, seed);
    for (double& v : xyz) v += gsl_ran_gaussian(rng, rms / std::sqrt(3.0));
    gsl_rng_free(rng);
    return xyz;
}

// Random sequential addition of unit spheres (no two closer than 1 d through any image) in a box
// of edge L: a disordered packing with the excluded volume of a fluid.
std::vector<double> random_spheres(int n, double L, unsigned seed, double offset = 0.0) {
    gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, seed);
    std::vector<double> xyz;
    const common::PeriodicBox box{L, offset};
    while (static_cast<int>(xyz.size()) < 3 * n) {
        const double p[3] = {L * gsl_rng_uniform(rng), L * gsl_rng_uniform(rng), L * gsl_rng_uniform(rng)};
        bool free = true;
        for (std::size_t j = 0; free && j < xyz.size(); j += 3) {
            const common::Separation d =
                common::nearest_image(xyz[j] - p[0], xyz[j + 1] - p[1], xyz[j + 2] - p[2], box);
            free = d.x * d.x + d.y * d.y + d.z * d.z >= 1.0;
        }
        if (free) xyz.insert(xyz.end(), {p[0], p[1], p[2]});
    }
    gsl_rng_free(rng);
    return xyz;
}

// The fast routine and the oracle: the same bonds, the same Σ Y_6m to the last bit, the same
// solid-bond counts and fraction.
void expect_same_as_oracle(const std::vector<double>& xyz, const common::PeriodicBox& box, const std::string& what) {
    SCOPED_TRACE(what);
    const test::BruteForceOrder oracle = test::brute_force_order(xyz, box);
    const common::BondOrder fast = common::bond_order(xyz, box, 1.4);
    const std::size_t n = xyz.size() / 3;
    ASSERT_EQ(fast.q.size(), n);
    std::size_t differing = 0;
    for (std::size_t i = 0; i < n; ++i) {
        EXPECT_EQ(static_cast<int>(fast.bonds(i)), oracle.bonds[i]) << "sphere " << i;
        for (int m = 0; m <= 6; ++m)
            if (fast.q[i][m] != oracle.q[i][m]) ++differing;
        for (std::int64_t b = fast.begin[i] + 1; b < fast.begin[i + 1]; ++b)
            EXPECT_LT(fast.index[b - 1], fast.index[b]) << "sphere " << i << ": bonds not in increasing index";
    }
    EXPECT_EQ(differing, 0u) << "q6m components that differ in some bit";
    EXPECT_EQ(common::solid_bonds(xyz, box), oracle.solid_bonds);
    EXPECT_EQ(common::solid_fraction(xyz, box), oracle.solid_fraction);
    std::printf("%s: solid fraction %.4f\n", what.c_str(), oracle.solid_fraction);
}

}  // namespace

TEST(SolidOrder, Y6mMatchesGslsSphericalHarmonics) {
    // GSL evaluates P_6^m by recurrence, the kernel by written-out polynomials: both are within a
    // few ulps of the truth; |Y_6m| ≤ 0.7, and 1e-13 is a few hundred ulps of that, far below any
    // error of a coefficient (the smallest, 1/16 √(13/4π), is 0.06).
    gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 5);
    for (int trial = 0; trial < 1000; ++trial) {
        common::Separation d;
        gsl_ran_dir_3d(rng, &d.x, &d.y, &d.z);
        const double r = 0.9 + 0.5 * gsl_rng_uniform(rng);
        d = {r * d.x, r * d.y, r * d.z};
        if (trial == 0) d = {0.0, 0.0, r};  // the poles, where sin θ = 0
        if (trial == 1) d = {0.0, 0.0, -r};
        common::Q6m q{};
        common::add_y6m(d, r, q);
        const double cos_theta = d.z / r, phi = std::atan2(d.y, d.x);
        for (int m = 0; m <= 6; ++m) {
            const std::complex<double> expected = gsl_sf_legendre_sphPlm(6, m, cos_theta) * std::polar(1.0, m * phi);
            EXPECT_NEAR(q[m].real(), expected.real(), 1e-13) << "m " << m << " trial " << trial;
            EXPECT_NEAR(q[m].imag(), expected.imag(), 1e-13) << "m " << m << " trial " << trial;
        }
        // Σ_m |Y_6m|² = 13/4π for every direction (the addition theorem).
        EXPECT_NEAR(common::q6m_norm2(q), 13.0 / (4.0 * std::numbers::pi), 1e-13);
    }
    gsl_rng_free(rng);
}

TEST(SolidOrder, NearestImageIsExactlyAntisymmetric) {
    // Bonds i→j and j→i must be the same bond: the routine and the oracle meet each pair from both ends.
    gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 9);
    const common::PeriodicBox box{8.06, 3.3};
    for (int trial = 0; trial < 1000; ++trial) {
        const double dx = 16 * gsl_rng_uniform(rng) - 8, dy = 16 * gsl_rng_uniform(rng) - 8,
                     dz = 16 * gsl_rng_uniform(rng) - 8;
        const common::Separation a = common::nearest_image(dx, dy, dz, box),
                                 b = common::nearest_image(-dx, -dy, -dz, box);
        EXPECT_EQ(a.x, -b.x);
        EXPECT_EQ(a.y, -b.y);
        EXPECT_EQ(a.z, -b.z);
        EXPECT_LE(std::fabs(a.y), 0.5 * box.length);
    }
    gsl_rng_free(rng);
}

TEST(SolidOrder, CellListEqualsTheBruteForceOracleBitForBit) {
    const double a = fcc_edge(0.5);  // nearest neighbours at a/√2 = 1.14 d, the next at a = 1.61 d
    const double L = 5 * a;
    expect_same_as_oracle(fcc(5, a), {L, 0.0}, "FCC, 500 spheres");
    expect_same_as_oracle(displaced(fcc(5, a), 0.05, 3), {L, 0.0}, "FCC displaced by 0.05 d");
    // Disorder: FCC displaced by 0.4 d rms (dense, bonds of every length), and random sequential
    // addition at phi = 0.3.
    expect_same_as_oracle(displaced(fcc(5, a), 0.4, 4), {L, 0.0}, "FCC displaced by 0.4 d");
    expect_same_as_oracle(random_spheres(300, L, 5), {L, 0.0}, "random sequential addition, phi 0.3");
    // Sheared: images across y shifted by an offset that is no lattice vector, so the lattice is
    // broken at the sheared face; an offset beyond L must act as its representative modulo L.
    expect_same_as_oracle(displaced(fcc(5, a), 0.05, 6), {L, 0.37 * a}, "displaced FCC, sheared box");
    expect_same_as_oracle(random_spheres(300, L, 7, 2.9), {L, 2.9}, "random spheres, sheared box");
    expect_same_as_oracle(random_spheres(300, L, 8, 2.9 + L), {L, 2.9 + L}, "random spheres, offset beyond L");
    // Small boxes: three cells a side (every cell is a neighbour of every other), and one cell.
    expect_same_as_oracle(displaced(fcc(3, a), 0.05, 9), {3 * a, 1.1}, "108 spheres, 3 cells a side, sheared");
    expect_same_as_oracle(displaced(fcc(2, a), 0.05, 10), {2 * a, 0.5}, "32 spheres, one cell");
}

TEST(SolidOrder, DisplacedFccIsSolidRandomSpheresAreNot) {
    // 0.05 d rms is thermal-like noise in a crystal; the perfect and displaced lattices read solid
    // everywhere (measured: every sphere of 500).
    const double a = fcc_edge(0.5);
    EXPECT_EQ(common::solid_fraction(fcc(5, a), {5 * a, 0.0}), 1.0);
    EXPECT_GE(common::solid_fraction(displaced(fcc(5, a), 0.05, 11), {5 * a, 0.0}), 0.99);
    // Random sequential addition at phi = 0.3 (RSA jams at 0.38): no order beyond excluded
    // volume; far below the watch's threshold of 0.1 (measured: no solid sphere of 1000).
    const double L = std::cbrt(1000 * std::numbers::pi / (6.0 * 0.3));
    const double fraction = common::solid_fraction(random_spheres(1000, L, 12), {L, 0.0});
    std::printf("random sequential addition, phi 0.3: solid fraction %.4f\n", fraction);
    EXPECT_LT(fraction, analysis::crystallised_solid_fraction);
}

TEST(SolidOrder, RunsOnALargeSystem) {
    // 32000 spheres (k = 20) of displaced FCC: the cell list on a realistic size, with its time
    // printed for the record (no bound: the machine is shared).
    const double a = fcc_edge(0.5);
    const std::vector<double> xyz = displaced(fcc(20, a), 0.05, 13);
    const auto started = std::chrono::steady_clock::now();
    const double fraction = common::solid_fraction(xyz, {20 * a, 0.0});
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    std::printf("32000 spheres: solid fraction %.5f in %.3f s\n", fraction, seconds);
    EXPECT_GE(fraction, 0.99);
}
