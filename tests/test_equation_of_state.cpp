// The elastic fluid's equation of state and collision rate against Carnahan–Starling and Enskog,
// and the exact hard-sphere identity between collision frequency and collisional pressure.
#include <gtest/gtest.h>

#include <numbers>

#include "helpers.hpp"

namespace {

struct Measured {
    test::Estimate z, z_collisional, omega;
};

// Melts the FCC start, checks it melted, then averages over 10 blocks of 400 collisions per particle.
Measured measure(double phi) {
    const int n = 500;
    auto sim = test::make_simulation(test::make_config(n, phi, 1.0, 0.0, 21));
    std::vector<edmd::Vec3> start(n);
    for (int i = 0; i < n; ++i) start[i] = sim.position_at(i, 0.0);
    sim.run_collisions(500 * n);
    // Melted: the mean squared displacement from the lattice sites exceeds 1 d², where a crystal's
    // stays near the Lindemann value (~0.01 d²).
    double msd = 0.0;
    const double L = sim.dynamics().box_length;
    for (int i = 0; i < n; ++i) {
        edmd::Vec3 r = sim.position_at(i, sim.time());
        for (int a = 0; a < 3; ++a) r[a] += sim.image(i)[a] * L;
        const edmd::Vec3 d = r - start[i];
        msd += edmd::dot(d, d) / n;
    }
    EXPECT_GT(msd, 1.0) << "phi = " << phi << ": the FCC start did not melt";

    const double volume = L * L * L;
    std::vector<double> z, zc, omega;
    for (int block = 0; block < 10; ++block) {
        sim.begin_averaging();
        sim.run_collisions(400 * n);
        const edmd::Accumulators s = sim.averages();
        const double t = sim.time() - s.start_time;
        const double temperature = (s.kinetic[0] + s.kinetic[1] + s.kinetic[2]) / (3.0 * (n - 1) * t);
        const double virial = s.collisional[0] + s.collisional[4] + s.collisional[8];
        const double pressure = (s.kinetic[0] + s.kinetic[1] + s.kinetic[2] + virial) / (3.0 * volume * t);
        z.push_back(pressure * volume / (n * temperature));
        zc.push_back(virial / (3.0 * n * temperature * t));
        omega.push_back(2.0 * static_cast<double>(sim.counters().collisions - s.start_collisions) / (n * t));
    }
    return {test::block_estimate(z), test::block_estimate(zc), test::block_estimate(omega)};
}

class EquationOfState : public ::testing::TestWithParam<double> {};

TEST_P(EquationOfState, MatchesCarnahanStarlingAndTheCollisionIdentity) {
    const double phi = GetParam();
    const Measured m = measure(phi);
    const double z_cs = test::carnahan_starling_z(phi);
    // The reference is Kolafa's correction of Carnahan–Starling (Kolafa, Labík & Malijevský, PCCP
    // 6, 2335 (2004)), Z = (1 + φ + φ² − (2/3)(φ³ + φ⁴))/(1 − φ)³, good to ~1e-4 in the fluid; CS
    // itself is low by |Z_K − Z_CS| (0.2 % at φ = 0.45). Tolerance: 4.8 block errors (Student's t,
    // 9 degrees of freedom, two-sided 1e-3) plus 1/N for the finite size of the NVE fluid, whose
    // pressure differs from the thermodynamic limit at order 1/N (0.2 % at N = 500).
    const double z_kolafa = (1 + phi + phi * phi - (2.0 / 3.0) * (std::pow(phi, 3) + std::pow(phi, 4))) / std::pow(1 - phi, 3);
    EXPECT_LT(std::fabs(m.z.mean / z_kolafa - 1.0), 4.8 * m.z.error / z_kolafa + 1.0 / 500)
        << "Z = " << m.z.mean << " ± " << m.z.error << ", Kolafa " << z_kolafa << ", CS " << z_cs;
    // ω = 6 (Z − 1) √(T/π) holds exactly for a Maxwellian fluid (flux-weighted ⟨|g·n|⟩ = √(πT));
    // both sides come from the same collisions, so their ratio is far more precise than 0.2 %.
    const double identity = 6.0 * m.z_collisional.mean / std::sqrt(std::numbers::pi);
    EXPECT_NEAR(m.omega.mean / identity, 1.0, 2e-3) << "omega = " << m.omega.mean << ", identity " << identity;
    if (phi == 0.30) {
        const double rho = 6.0 * phi / std::numbers::pi;
        const double enskog = 4.0 * rho * test::carnahan_starling_contact(phi) * std::sqrt(std::numbers::pi);
        EXPECT_NEAR(m.omega.mean / enskog, 1.0, 1e-2) << "omega = " << m.omega.mean << ", Enskog " << enskog;
    }
    std::printf("phi %.2f: Z = %.5f +- %.5f (CS %.5f), omega = %.4f +- %.4f\n", phi, m.z.mean, m.z.error, z_cs,
                m.omega.mean, m.omega.error);
}

INSTANTIATE_TEST_SUITE_P(ElasticFluid, EquationOfState, ::testing::Values(0.30, 0.40, 0.45));

}  // namespace
