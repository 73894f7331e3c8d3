// The sheared inelastic steady state: energy balance with the loss recomputed from every collision,
// the linear mean flow, a temperature that forgets its start and scales as γ̇², and kinetic
// theory's T/(γ̇d)² in the moderately dense regime.
#include <gtest/gtest.h>

#include <algorithm>

#include "helpers.hpp"
#include "independent_oracle.hpp"

namespace {

struct SteadyState {
    test::Estimate temperature;  // T/(γ̇d)² from the engine's kinetic accumulator (time integral)
    test::Estimate sampled_minus_integrated;  // per block: T sampled here at 200 instants less the above
    double work = 0.0;          // the engine's shear work, −γ̇ V t P_xy (its pressure tensor)
    double dissipated = 0.0;    // Σ ¼(1 − e²)(g·n)² recomputed here from each collision's velocities
    double energy_change = 0.0, worst_balance = 0.0;  // E(end) − E(start); the largest |ΔE − (W − D)| of a block
    std::vector<test::Estimate> flow_by_slab;  // ⟨Δu_x⟩ in 10 slabs of y
};

// e = 0.9, N = 500; 10 blocks of `block` collisions per particle after `warmup`.
SteadyState measure(double phi, double temperature0, int warmup, int block, double shear_rate = 1.0) {
    const int n = 500, slabs = 10, blocks = 10;
    auto sim = test::make_simulation(test::make_config(n, phi, 0.9, shear_rate, 41, temperature0));
    sim.run_collisions(static_cast<std::int64_t>(warmup) * n);
    const double L = sim.dynamics().box_length;
    SteadyState out;
    std::vector<double> temperatures, differences;
    std::vector<std::vector<double>> flow(slabs);
    // Samples must fall at instants chosen without looking at the trajectory (just after a
    // collision the velocities are not those of a random instant), so each block is a fixed
    // stretch of time cut into 200 intervals, sampled at their midpoints: its length is `block`
    // collisions per particle at the collision rate of the last 20 % of the warm-up.
    const double rate_start = sim.time();
    sim.run_collisions(static_cast<std::int64_t>(warmup) * n / 5);
    const double interval = (sim.time() - rate_start) / (warmup / 5.0) * block / 200.0;
    test::CollisionWatcher watcher(sim);  // from here on every event goes through it
    test::WatchedCollision collision;
    const double e = sim.dynamics().restitution;
    auto advance_to = [&](double t, double& dissipated) {  // every event before t, loss recomputed
        while (sim.next_event_time() <= t)
            if (watcher.step(sim, collision)) {
                const double gn = collision.normal_speed();
                dissipated += 0.25 * (1.0 - e * e) * gn * gn;
            }
    };
    for (int b = 0; b < blocks; ++b) {
        sim.begin_averaging();
        const double start = sim.time();
        const double energy_start = sim.kinetic_energy_at(start);
        double dissipated = 0.0;
        // Sample the flow profile and Σ|Δu|² 200 times, extrapolating without disturbing the dynamics.
        std::vector<double> sum(slabs, 0.0), count(slabs, 0.0);
        double sampled = 0.0;  // Σ over the samples of Σ|Δu|² / (3 (N − 1))
        for (int s = 0; s < 200; ++s) {
            const double t = start + (s + 0.5) * interval;
            advance_to(t, dissipated);
            for (int i = 0; i < n; ++i) {
                const double y = sim.position_at(i, t).y;
                const int slab = std::clamp(static_cast<int>(y / L * slabs), 0, slabs - 1);
                const edmd::Vec3 u = sim.fluctuating_velocity_at(i, t);
                sum[slab] += u.x;
                count[slab] += 1.0;
                sampled += edmd::dot(u, u) / (3.0 * (n - 1));
            }
        }
        const double end = start + 200 * interval;
        advance_to(end, dissipated);
        for (int k = 0; k < slabs; ++k) flow[k].push_back(sum[k] / count[k]);
        const edmd::Accumulators a = sim.averages_at(end);
        const double t = end - a.start_time;
        const double g2 = shear_rate * shear_rate;
        temperatures.push_back((a.kinetic[0] + a.kinetic[1] + a.kinetic[2]) / (3.0 * (n - 1) * t) / g2);
        differences.push_back(sampled / 200.0 / g2 - temperatures.back());
        const double work = edmd::shear_work(a, shear_rate), change = sim.kinetic_energy_at(end) - energy_start;
        out.work += work;
        out.dissipated += dissipated;
        out.energy_change += change;
        out.worst_balance = std::max(out.worst_balance, std::fabs(change - (work - dissipated)) / (std::fabs(work) + dissipated));
    }
    out.temperature = test::block_estimate(temperatures);
    out.sampled_minus_integrated = test::block_estimate(differences);
    for (int k = 0; k < slabs; ++k) out.flow_by_slab.push_back(test::block_estimate(flow[k]));
    return out;
}

void check_common(const SteadyState& s, double phi) {
    // In every block the energy the engine's pressure tensor says the boundary put in, less the
    // loss recomputed from the collisions, is the change of the kinetic energy: exact up to the
    // round-off of ~10^5 terms of O(1), 1e-9 relative. (Were the restitution applied wrongly,
    // the real loss and the recomputed one would part by far more.)
    EXPECT_LT(s.worst_balance, 1e-9) << "phi " << phi;
    // Steady state: what the boundary puts in, collisions take out. The kinetic energy (3/2) N T
    // ≈ 10³ fluctuates by about √(3N/2) T ≈ 35 (canonical estimate), so ΔE over the run is of that
    // size, ~2e-4 of W ≈ 2.5×10⁵; 1e-3 is five of those (and holds the slow end of the relaxation
    // from T0 = 10 besides).
    EXPECT_NEAR(s.dissipated / s.work, 1.0, 1e-3) << "phi " << phi << ", dE = " << s.energy_change;
    // The temperature the engine integrates along every flight against the one sampled here at
    // 200 instants per block from the velocities: the same quantity, so the per-block difference
    // averages to zero; its error comes from 10 blocks, so mean/error follows Student's t with 9
    // degrees of freedom, and 5.5 errors is a two-sided 4e-4 test (as for the slabs below).
    EXPECT_LT(std::fabs(s.sampled_minus_integrated.mean), 5.5 * s.sampled_minus_integrated.error)
        << "phi " << phi << ": sampled less integrated T = " << s.sampled_minus_integrated.mean << " ± "
        << s.sampled_minus_integrated.error;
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
    // Kinetic theory at e = 0.9: Lun et al. (1984) 1.39, Garzó–Dufty 1.43. This band is a model
    // allowance (10 % beyond either theory, whose neglect of velocity correlations is not known to
    // better accuracy here), not a statistical tolerance, and it only catches gross errors such as
    // a restitution applied as (1 + e)/2 (T ≈ 2.7). The temperature is pinned statistically by the
    // agreement of the two starts above (3 combined errors), by the sampled against the integrated
    // T (check_common), and exactly by the shear-rate scaling of the dense test.
    EXPECT_GT(cold.temperature.mean, 0.9 * 1.39);
    EXPECT_LT(cold.temperature.mean, 1.1 * 1.43);
    std::printf("W = %.6g, D = %.6g, dE = %.4g; W = %.6g, D = %.6g, dE = %.4g\n", cold.work, cold.dissipated,
                cold.energy_change, hot.work, hot.dissipated, hot.energy_change);
    std::printf("phi %.4f: T/(shear d)^2 = %.4f +- %.4f (from T0 = 1), %.4f +- %.4f (from T0 = 10)\n", phi,
                cold.temperature.mean, cold.temperature.error, hot.temperature.mean, hot.temperature.error);
}

TEST(Shear, DenseSteadyStateBalancesEnergyWithALinearProfileAndScalesWithTheShearRate) {
    const double phi = 0.5;
    const SteadyState s = measure(phi, 1.0, 500, 300);
    check_common(s, phi);
    // Hard spheres have no time scale of their own: sheared at γ̇ = 2 from T0 = 4, the run is the
    // γ̇ = 1 run from T0 = 1 with every time halved and every velocity doubled. Scaling by a power of
    // two is exact in binary floating point, so the two runs are the same bit for bit and T/(γ̇d)²
    // must agree to round-off (1e-12 relative is the bound; 0 is what a correct engine gives). A
    // piece of the code that mixed τ into a sheared run, such as an image speed that ignores γ̇ or
    // a time constant kept in absolute units, breaks it. Kinetic theory says about 0.89 here but is
    // not expected to hold at φ = 0.5: reported, not asserted.
    const SteadyState fast = measure(phi, 4.0, 500, 300, 2.0);
    check_common(fast, phi);
    EXPECT_NEAR(fast.temperature.mean, s.temperature.mean, 1e-12 * s.temperature.mean)
        << "T/(shear d)^2 at shear rate 1: " << s.temperature.mean << ", at 2: " << fast.temperature.mean;
    std::printf("phi 0.5: T difference between the shear rates %.3g\n", s.temperature.mean - fast.temperature.mean);
    std::printf("phi 0.5: W = %.6g, D = %.6g, dE = %.4g\n", s.work, s.dissipated, s.energy_change);
    std::printf("phi 0.5: T/(shear d)^2 = %.4f +- %.4f at shear rate 1, %.4f +- %.4f at 2 (kinetic theory ~0.89)\n",
                s.temperature.mean, s.temperature.error, fast.temperature.mean, fast.temperature.error);
}
