// Freely cooling inelastic spheres (no shear): the loss per collision and Haff's law.
// N = 1372 at φ = 0.10 gives a box of 19.3 d, below the shear-instability length (~28 d there),
// so the gas stays homogeneous while T/T0 > 0.25.
#include <gtest/gtest.h>

#include <numbers>

#include "helpers.hpp"

namespace {

struct CoolingRun {
    double loss_slope = 0.0;  // d ln T / d(C/N), least squares through the origin
    double haff_rate = 0.0;   // ζ from the slope of T^(-1/2) against t: T^(-1/2) = T0^(-1/2) (1 + ζ t / 2)
    double worst_haff = 0.0;  // largest |T / T_Haff − 1| along the run, with T_Haff from Enskog's ζ0
};

// Melts the FCC start elastically into an equilibrium gas at T0 = 1, switches to e and records
// T every N/4 collisions while T/T0 > 0.25.
CoolingRun cool(int n, double phi, double e, unsigned seed, double zeta0) {
    auto sim = test::make_simulation(test::make_config(n, phi, 1.0, 0.0, seed));
    sim.run_collisions(50 * n);
    sim.set_restitution(e);
    const double t0 = sim.time();
    const double temperature0 = edmd::temperature_of(sim.kinetic_energy_at(t0), n);
    const std::int64_t c0 = sim.counters().collisions;
    double sxy = 0.0, sxx = 0.0;
    double st = 0.0, su = 0.0, stt = 0.0, stu = 0.0;
    int points = 0;
    CoolingRun out;
    while (true) {
        sim.run_collisions(n / 4);
        const double temperature = edmd::temperature_of(sim.kinetic_energy_at(sim.time()), n);
        if (temperature / temperature0 < 0.25) break;
        const double c = static_cast<double>(sim.counters().collisions - c0) / n, t = sim.time() - t0;
        sxy += c * std::log(temperature / temperature0);
        sxx += c * c;
        const double u = std::sqrt(temperature0 / temperature);
        st += t; su += u; stt += t * t; stu += t * u;
        ++points;
        const double haff = temperature0 / std::pow(1.0 + 0.5 * zeta0 * t, 2);
        out.worst_haff = std::max(out.worst_haff, std::fabs(temperature / haff - 1.0));
    }
    EXPECT_GT(points, 20);
    out.loss_slope = sxy / sxx;
    out.haff_rate = 2.0 * (points * stu - st * su) / (points * stt - st * st);
    return out;
}

}  // namespace

TEST(Cooling, EnergyLossPerCollisionAndHaffsLaw) {
    const int n = 1372, seeds = 8;
    const double phi = 0.10, e = 0.9;
    // Haff: T = T0 / (1 + ζ0 t / 2)², ζ0 = (1 − e²) ω0 / 3, ω0 = 4 ρ g(1) √(π T0) (Enskog, CS g(1)).
    const double rho = 6.0 * phi / std::numbers::pi;
    const double omega0 = 4.0 * rho * test::carnahan_starling_contact(phi) * std::sqrt(std::numbers::pi);
    const double zeta0 = (1.0 - e * e) * omega0 / 3.0;
    std::vector<double> slopes, rates;
    double worst_haff = 0.0;
    for (int s = 0; s < seeds; ++s) {
        const CoolingRun r = cool(n, phi, e, 31 + s, zeta0);
        slopes.push_back(r.loss_slope);
        rates.push_back(r.haff_rate);
        worst_haff = std::max(worst_haff, r.worst_haff);
    }
    const test::Estimate slope = test::block_estimate(slopes), rate = test::block_estimate(rates);
    // Errors from 8 independent seeds: a deviation over its error follows Student's t with 7
    // degrees of freedom, and 4 errors is a two-sided 0.5 % test. On top, what the theories
    // leave out, stated as an allowance: the cooling state's velocity distribution is not
    // Maxwellian, its Sonine coefficient a2 = 16(1−e)(1−2e²)/(81 − 17e + 30e²(1−e)) = −0.0146 at
    // e = 0.9 (van Noije & Ernst 1998) scales the loss per collision by 1 + a2/4 and the cooling
    // rate by 1 + 3a2/16 (and the run starts Maxwellian, so only part of it shows).
    const double a2 = 16.0 * (1.0 - e) * (1.0 - 2.0 * e * e) / (81.0 - 17.0 * e + 30.0 * e * e * (1.0 - e));
    // Per collision per particle the loss is (1 − e²) T (flux-weighted ⟨(g·n)²⟩ = 4T for a
    // Maxwellian), so d ln T / d(C/N) = −(2/3)(1 − e²).
    const double expected = -(2.0 / 3.0) * (1.0 - e * e);
    EXPECT_LT(std::fabs(slope.mean / expected - 1.0), std::fabs(a2) / 4.0 + 4.0 * slope.error / std::fabs(expected))
        << "slope " << slope.mean << " ± " << slope.error << " vs " << expected;
    // Haff's law, as the rate fitted to T^(-1/2) = T0^(-1/2)(1 + ζt/2) against Enskog's ζ0. The
    // allowance: 3|a2|/16 = 0.3 % for the Sonine part, and 1 % for what the Enskog rate with the
    // equilibrium contact value leaves out in the cooling state at φ = 0.1 (correlated
    // recollisions, a contact value that inelasticity raises); for the elastic fluid the same rate
    // is right to 0.1 % here (Z − 1 = 4φ g(1) with Carnahan–Starling's Z).
    EXPECT_LT(std::fabs(rate.mean / zeta0 - 1.0), 3.0 * std::fabs(a2) / 16.0 + 0.01 + 4.0 * rate.error / zeta0)
        << "zeta " << rate.mean << " ± " << rate.error << " vs Enskog " << zeta0;
    std::printf("cooling: d lnT / d(C/N) = %.5f +- %.5f (theory %.5f); zeta = %.5f +- %.5f (Enskog %.5f); "
                "worst single-run Haff deviation %.4f\n",
                slope.mean, slope.error, expected, rate.mean, rate.error, zeta0, worst_haff);
}
