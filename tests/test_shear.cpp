// The sheared inelastic steady state: energy balance, the linear mean flow, a temperature that forgets
// its start, and kinetic theory's T/(γ̇d)² in the moderately dense regime.
#include <gtest/gtest.h>

#include "helpers.hpp"

namespace {

struct SteadyState {
    test::Estimate temperature;
    double work = 0.0, dissipated = 0.0;
    std::vector<test::Estimate> flow_by_slab;  // ⟨Δu_x⟩ in 10 slabs of y
};

// e = 0.9, γ̇ = 1, N = 500; 10 blocks of `block` collisions per particle after `warmup`.
SteadyState measure(double phi, double temperature0, int warmup, int block) {
    const int n = 500, slabs = 10, blocks = 10;
    auto sim = test::make_simulation(test::make_config(n, phi, 0.9, 1.0, 41, temperature0));
    sim.run_collisions(static_cast<std::int64_t>(warmup) * n);
    const double L = sim.dynamics().box_length;
    SteadyState out;
    std::vector<double> temperatures;
    std::vector<std::vector<double>> flow(slabs);
    for (int b = 0; b < blocks; ++b) {
        sim.begin_averaging();
        // Sample the flow profile 200 times per block, extrapolating without disturbing the dynamics.
        std::vector<double> sum(slabs, 0.0), count(slabs, 0.0);
        const std::int64_t per_sample = static_cast<std::int64_t>(block) * n / 200;
        for (int s = 0; s < 200; ++s) {
            sim.run_collisions(per_sample);
            const double t = sim.time();
            for (int i = 0; i < n; ++i) {
                const double y = sim.position_at(i, t).y;
                const int slab = std::clamp(static_cast<int>(y / L * slabs), 0, slabs - 1);
                sum[slab] += sim.fluctuating_velocity_at(i, t).x;
                count[slab] += 1.0;
            }
        }
        for (int k = 0; k < slabs; ++k) flow[k].push_back(sum[k] / count[k]);
        const edmd::Accumulators a = sim.averages();
        const double t = sim.time() - a.start_time;
        temperatures.push_back((a.kinetic[0] + a.kinetic[1] + a.kinetic[2]) / (3.0 * (n - 1) * t));
        out.work += edmd::shear_work(a, 1.0);
        out.dissipated += a.dissipated;
    }
    out.temperature = test::block_estimate(temperatures);
    for (int k = 0; k < slabs; ++k) out.flow_by_slab.push_back(test::block_estimate(flow[k]));
    return out;
}

void check_common(const SteadyState& s, double phi) {
    // Steady state: what the boundary puts in, collisions take out. Over 10^6 collisions the
    // fluctuation of the stored energy (~√N T) is below 1e-3 of either.
    EXPECT_NEAR(s.dissipated / s.work, 1.0, 0.01) << "phi " << phi;
    // The mean flow is γ̇(y − L/2): the fluctuating velocity averages to zero in every slab. With
    // errors from 10 blocks, mean/error follows Student's t with 9 degrees of freedom: beyond 5.5 with
    // odds 4e-4 per slab, so a false alarm among the 20 slabs of a test stays below 1 %. A wrong mean
    // flow would miss by ~γ̇L/10 = 1, a hundred times these errors.
    for (std::size_t k = 0; k < s.flow_by_slab.size(); ++k)
        EXPECT_LT(std::fabs(s.flow_by_slab[k].mean), 5.5 * s.flow_by_slab[k].error + 1e-12)
            << "phi " << phi << " slab " << k << ": " << s.flow_by_slab[k].mean << " ± " << s.flow_by_slab[k].error;
}

}  // namespace

TEST(Shear, ModeratelyDenseSteadyStateForgetsItsStartAndMatchesKineticTheory) {
    const double phi = 0.2618;  // L = 10 d at N = 500
    const SteadyState cold = measure(phi, 1.0, 300, 200);
    const SteadyState hot = measure(phi, 10.0, 300, 200);
    check_common(cold, phi);
    check_common(hot, phi);
    const double combined = std::hypot(cold.temperature.error, hot.temperature.error);
    EXPECT_LT(std::fabs(cold.temperature.mean - hot.temperature.mean), 3.0 * combined)
        << "T from T0 = 1: " << cold.temperature.mean << ", from T0 = 10: " << hot.temperature.mean;
    // Kinetic theory at e = 0.9: Lun et al. (1984) 1.39, Garzó–Dufty 1.43; within 10 % of that range.
    EXPECT_GT(cold.temperature.mean, 0.9 * 1.39);
    EXPECT_LT(cold.temperature.mean, 1.1 * 1.43);
    std::printf("phi %.4f: T/(shear d)^2 = %.4f +- %.4f (from T0 = 1), %.4f +- %.4f (from T0 = 10)\n", phi,
                cold.temperature.mean, cold.temperature.error, hot.temperature.mean, hot.temperature.error);
}

TEST(Shear, DenseSteadyStateBalancesEnergyWithALinearProfile) {
    const double phi = 0.5;
    const SteadyState s = measure(phi, 1.0, 500, 300);
    check_common(s, phi);
    // Kinetic theory says about 0.89 here but is not expected to hold: reported, not asserted.
    std::printf("phi 0.5: T/(shear d)^2 = %.4f +- %.4f (kinetic theory ~0.89)\n", s.temperature.mean,
                s.temperature.error);
}
