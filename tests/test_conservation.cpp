// Conservation laws where the physics conserves: energy and momentum of the elastic fluid to
// round-off; under shear, momentum in y and z and the fluctuating momentum Σ Δu, and the exact
// energy balance E(t1) − E(t0) = W − D between shear work and dissipation.
#include <gtest/gtest.h>

#include <tuple>

#include "helpers.hpp"
#include "independent_oracle.hpp"

TEST(Conservation, ElasticFluidKeepsEnergyAndMomentumToRoundOff) {
    auto sim = test::make_simulation(test::make_config(500, 0.5, 1.0, 0.0, 11));
    const double e0 = sim.kinetic_energy_at(sim.time());
    sim.run_collisions(1000000);
    const double e1 = sim.kinetic_energy_at(sim.time());
    // Each collision changes the energy by ~1e-16 relative; 10^6 of them random-walk to ~1e-13.
    EXPECT_LT(std::fabs(e1 - e0) / e0, 1e-10);
    const edmd::Vec3 p = sim.momentum();
    EXPECT_LT(edmd::norm(p), 1e-10);
    EXPECT_EQ(sim.counters().overlaps, 0);
}

namespace {

// ½ Σ |v − γ̇ (y − L/2) e_x|², from the public positions and velocities.
double fluctuating_kinetic_energy(const edmd::Simulation& sim, double t) {
    const double L = sim.dynamics().box_length, shear_rate = sim.dynamics().shear_rate;
    double sum = 0.0;
    for (int id = 0; id < sim.size(); ++id) {
        edmd::Vec3 u = sim.velocity(id);
        u.x -= shear_rate * (sim.position_at(id, t).y - 0.5 * L);
        sum += edmd::dot(u, u);
    }
    return 0.5 * sum;
}

// Σ Δu_x Δu_y and Σ Δu_y² at time t (between events both change only at collisions; along the
// flights d(Δu_x)/dt = −γ̇ v_y, so Σ Δu_x Δu_y falls at the rate γ̇ Σ Δu_y²).
std::pair<double, double> shear_sums(const edmd::Simulation& sim, double t) {
    const double L = sim.dynamics().box_length, shear_rate = sim.dynamics().shear_rate;
    double xy = 0.0, yy = 0.0;
    for (int id = 0; id < sim.size(); ++id) {
        const edmd::Vec3 v = sim.velocity(id);
        xy += (v.x - shear_rate * (sim.position_at(id, t).y - 0.5 * L)) * v.y;
        yy += v.y * v.y;
    }
    return {xy, yy};
}

void check_sheared(double restitution) {
    const double shear_rate = 1.0;
    auto sim = test::make_simulation(test::make_config(500, 0.5, restitution, shear_rate, 12));
    sim.run_collisions(20000);
    sim.begin_averaging();
    const double t0 = sim.time();
    const double e0 = sim.kinetic_energy_at(t0), e0_here = fluctuating_kinetic_energy(sim, t0);
    // The same balance recomputed outside the engine, collision by collision: the loss the rule
    // prescribes, ¼(1 − e²)(g·n)², from each pair's velocities just before contact (the configured
    // e, not the engine's arithmetic); the collisional virial Σ r_y Δp_x from the contact vector
    // and the velocity change each sphere received; the kinetic part ∫ Σ Δu_x Δu_y dt, exact
    // because between collisions it is linear in time.
    test::CollisionWatcher watcher(sim);
    test::WatchedCollision c;
    double dissipated = 0.0, virial_yx = 0.0, kinetic_xy = 0.0, t_last = t0;
    auto [xy, yy] = shear_sums(sim, t0);
    const std::int64_t target = sim.counters().collisions + 200000;
    while (sim.counters().collisions < target) {
        if (!watcher.step(sim, c)) continue;
        const double dt = c.time - t_last;
        kinetic_xy += xy * dt - 0.5 * shear_rate * yy * dt * dt;
        const double gn = c.normal_speed();
        dissipated += 0.25 * (1.0 - restitution * restitution) * gn * gn;
        virial_yx += c.before.dr.y * c.delta_v_i.x;
        std::tie(xy, yy) = shear_sums(sim, c.time);
        t_last = c.time;
    }
    const double t1 = sim.time();
    kinetic_xy += xy * (t1 - t_last) - 0.5 * shear_rate * yy * (t1 - t_last) * (t1 - t_last);
    const double e1 = sim.kinetic_energy_at(t1);
    const edmd::Accumulators sums = sim.averages();
    // Lees–Edwards crossings change lab momentum in x only; y and z stay at round-off.
    EXPECT_LT(std::fabs(sim.momentum().y), 1e-10);
    EXPECT_LT(std::fabs(sim.momentum().z), 1e-10);
    // Σ Δu is conserved exactly by collisions, crossings and free flight (Σ v_y = 0).
    EXPECT_LT(edmd::norm(sim.fluctuating_momentum_at(t1)), 1e-9);
    // Energy balance: W = −γ̇ (∫ΣΔu_xΔu_y dt + Σ r_y Δp_x), exact up to round-off.
    const double work = edmd::shear_work(sums, 1.0);
    const double balance = (e1 - e0) - (work - sums.dissipated);
    EXPECT_LT(std::fabs(balance), 1e-9 * (std::fabs(work) + sums.dissipated))
        << "dE = " << e1 - e0 << ", W = " << work << ", D = " << sums.dissipated;
    // The independent balance: every term above recomputed here. The sums hold 2×10⁵ terms of
    // O(1) (W and D ~ 10⁴ here), so round-off is ~1e-12 relative; 1e-9 of W + D is the bound. A
    // collision rule whose restitution differs from e by 1 % changes the loss by ~2 % of D.
    const double work_here = -shear_rate * (kinetic_xy + virial_yx);
    const double de_here = fluctuating_kinetic_energy(sim, t1) - e0_here;
    EXPECT_LT(std::fabs(de_here - (work_here - dissipated)), 1e-9 * (std::fabs(work_here) + dissipated))
        << "dE = " << de_here << ", W = " << work_here << ", D from (g.n)^2 = " << dissipated;
    // And the engine's accumulators agree with the recomputation term by term.
    EXPECT_NEAR(sums.dissipated, dissipated, 1e-9 * (dissipated + 1.0));
    EXPECT_NEAR(work, work_here, 1e-9 * std::fabs(work_here));
    if (restitution == 1.0) {
        EXPECT_EQ(sums.dissipated, 0.0);
    } else {
        EXPECT_GT(dissipated, 0.1 * std::fabs(work_here)) << "the inelastic case must dissipate";
    }
}

}  // namespace

TEST(Conservation, ShearedElasticKeepsTransverseMomentumAndEnergyBalance) { check_sheared(1.0); }

TEST(Conservation, ShearedInelasticKeepsTransverseMomentumAndEnergyBalance) { check_sheared(0.9); }
