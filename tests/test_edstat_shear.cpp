// A sheared many-body run through edsim and edstat, as a user makes it, against what the test
// recomputes itself: the affine-free MSD_x from the stored snapshots (∫Δu_x dt as the unwrapped x
// less γ̇∫(Y − L/2)dt), ψ_xy from the snapshots' velocities with its sign, and P_xy from a
// collisional virial and kinetic integral summed collision by collision over the same trajectory,
// re-run in this process through the engine's public interface.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <fstream>
#include <tuple>

#include "h5file.hpp"
#include "helpers.hpp"
#include "independent_oracle.hpp"
#include "table_reader.hpp"

namespace fs = std::filesystem;

namespace {

constexpr int particles = 108;
constexpr double phi = 0.4, restitution = 0.9, shear_rate = 1.0, interval = 0.01;
constexpr int equilibration = 200, production = 300, blocks = 10, lags = 150;
constexpr unsigned seed = 3;

int run_status(const std::string& command) {
    const int raw = std::system(command.c_str());
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

double column_at(const analysis::ReadTable& t, std::size_t row, const std::string& name) {
    for (std::size_t c = 0; c < t.columns.size(); ++c)
        if (t.columns[c] == name) return t.rows.at(row).at(c);
    throw std::runtime_error("no column " + name + " in " + t.path);
}

// The stored frames that fall on the sampling grid t0 + k·interval (the run file adds the final
// state, off the grid): positions, velocities, the continuous (unwrapped) positions.
struct Frames {
    std::vector<double> time;
    std::vector<std::vector<edmd::Vec3>> r, v, unwrapped;
};

Frames read_grid_frames(const fs::path& file, double L) {
    const common::h5::Handle f = common::h5::open_file(file.string());
    std::vector<hsize_t> dims;
    const auto time = common::h5::read_doubles(f, "/particles/all/position/time");
    const auto position = common::h5::read_doubles(f, "/particles/all/position/value", &dims);
    const auto velocity = common::h5::read_doubles(f, "/particles/all/velocity/value");
    const auto image = common::h5::read_int64s(f, "/particles/all/image/value");
    const auto edges = common::h5::read_doubles(f, "/particles/all/box/edges/value");
    Frames out;
    const std::size_t n = dims.at(1);
    for (std::size_t k = 0; k < time.size(); ++k) {
        if (std::fabs(time[k] - (time[0] + static_cast<double>(k) * interval)) > 1e-9) continue;
        const double tilt = edges[9 * k + 3];
        std::vector<edmd::Vec3> r(n), v(n), u(n);
        for (std::size_t i = 0; i < n; ++i) {
            const std::size_t at = 3 * (k * n + i);
            r[i] = {position[at], position[at + 1], position[at + 2]};
            v[i] = {velocity[at], velocity[at + 1], velocity[at + 2]};
            // position + image · edges, edges rows (L, 0, 0), (tilt, L, 0), (0, 0, L)
            u[i] = {r[i].x + image[at] * L + image[at + 1] * tilt, r[i].y + image[at + 1] * L, r[i].z + image[at + 2] * L};
        }
        out.time.push_back(time[k]);
        out.r.push_back(r);
        out.v.push_back(v);
        out.unwrapped.push_back(u);
    }
    return out;
}

class EdstatShear : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        std::string pattern = (fs::temp_directory_path() / "edstat_shear_XXXXXX").string();
        ASSERT_NE(mkdtemp(pattern.data()), nullptr);
        dir_ = pattern;
        std::ofstream(dir_ / "run.toml") << "[system]\nparticles = " << particles << "\npacking_fraction = " << phi
                                         << "\n[dynamics]\nrestitution = " << restitution << "\nshear_rate = " << shear_rate
                                         << "\n[run]\nequilibration = " << equilibration << "\nproduction = " << production
                                         << "\nblocks = " << blocks << "\nseed = " << seed << "\n[sample]\ninterval = "
                                         << interval << "\nsnapshot_interval = " << interval
                                         << "\ncorrelator = \"exact\"\nexact_lags = " << lags << "\n";
        const std::string run = "timeout 120 " + std::string(EDSIM_BINARY) + " run " + (dir_ / "run.toml").string() +
                                " -o " + (dir_ / "run.h5").string() + " --quiet";
        ASSERT_EQ(run_status(run), 0) << run;
        for (const char* kind : {"vacf", "msd", "summary"}) {
            const std::string command = "timeout 60 " + std::string(EDSTAT_BINARY) + " " + kind + " " +
                                        (dir_ / "run.h5").string() + " -o " + (dir_ / (std::string(kind) + ".tsv")).string();
            ASSERT_EQ(run_status(command), 0) << command;
        }
    }
    static void TearDownTestSuite() { fs::remove_all(dir_); }
    static fs::path dir_;
};

fs::path EdstatShear::dir_;

double box_length() { return std::cbrt(particles * std::numbers::pi / (6.0 * phi)); }

}  // namespace

TEST_F(EdstatShear, MsdXIsTheIntegralOfTheFluctuatingVelocityRecomputedFromSnapshots) {
    const double L = box_length();
    const Frames f = read_grid_frames(dir_ / "run.h5", L);
    const std::size_t frames = f.time.size(), n = particles;
    ASSERT_GT(frames, 1000u);
    // D_x(s) = X(s) − γ̇ ∫ (Y − L/2) dt, the integral by the trapezoid over the frames.
    std::vector<std::vector<double>> dx(frames, std::vector<double>(n));
    std::vector<double> integral(n, 0.0);
    for (std::size_t s = 0; s < frames; ++s) {
        for (std::size_t i = 0; i < n; ++i) {
            if (s > 0)
                integral[i] += 0.5 * (f.unwrapped[s][i].y + f.unwrapped[s - 1][i].y - L) * (f.time[s] - f.time[s - 1]);
            dx[s][i] = f.unwrapped[s][i].x - shear_rate * integral[i];
        }
    }
    analysis::ReadTable t = analysis::read_table((dir_ / "msd.tsv").string());
    ASSERT_GT(t.rows.size(), 100u);
    double worst = 0.0, lab_frame_worst = 0.0;
    for (std::size_t row = 0; row < t.rows.size(); row += 7) {
        const double lag = column_at(t, row, "t");
        const auto k = static_cast<std::size_t>(std::llround(lag / interval));
        ASSERT_LT(k, frames);
        double sum = 0.0, lab = 0.0;
        for (std::size_t s = 0; s + k < frames; ++s)
            for (std::size_t i = 0; i < n; ++i) {
                const double d = dx[s + k][i] - dx[s][i];
                sum += d * d;
                const double plain = f.unwrapped[s + k][i].x - f.unwrapped[s][i].x;
                lab += plain * plain;
            }
        const double msd = sum / static_cast<double>((frames - k) * n), plain = lab / static_cast<double>((frames - k) * n);
        worst = std::max(worst, std::fabs(column_at(t, row, "msd_x") / msd - 1.0));
        lab_frame_worst = std::max(lab_frame_worst, std::fabs(plain / msd - 1.0));
    }
    // Same frames, same pairs of samples: only the trapezoid differs from the exact integral.
    // Across a collision Y bends by |Δv_y| ≲ 2 in one frame interval Δt = 0.01, so the trapezoid
    // misses by at most |Δv_y| Δt²/8 ≈ 2.5e-5 d there, against a displacement of ~1e-2 d at the
    // shortest lag (1e-3 of it) in the ~15 % of intervals that hold a collision; these errors are
    // random in sign, so the MSD is off by a few 1e-4 at most (1e-5 seen). 1e-3 is the tolerance; the
    // unwrapped, lab-frame displacement (what an integral of v_x gives) differs by factors.
    EXPECT_LT(worst, 1e-3);
    EXPECT_GT(lab_frame_worst, 1.0) << "the mean flow's share must be large for the test to mean anything";
    std::printf("MSD_x: worst relative difference %.3g; lab-frame MSD differs by up to %.3g\n", worst, lab_frame_worst);
}

TEST_F(EdstatShear, PsiXyHasTheSignOfShearAndMatchesTheSnapshots) {
    const double L = box_length();
    const Frames f = read_grid_frames(dir_ / "run.h5", L);
    const std::size_t frames = f.time.size(), n = particles;
    auto du = [&](std::size_t s, std::size_t i) {
        edmd::Vec3 u = f.v[s][i];
        u.x -= shear_rate * (f.r[s][i].y - 0.5 * L);
        return u;
    };
    auto c_xy = [&](std::size_t k) {  // ⟨Δu_x(t0 + k Δt) Δu_y(t0)⟩ over every pair of frames
        double sum = 0.0;
        for (std::size_t s = 0; s + k < frames; ++s)
            for (std::size_t i = 0; i < n; ++i) sum += du(s + k, i).x * du(s, i).y;
        return sum / static_cast<double>((frames - k) * n);
    };
    double yy = 0.0;
    for (std::size_t s = 0; s < frames; ++s)
        for (std::size_t i = 0; i < n; ++i) yy += du(s, i).y * du(s, i).y / static_cast<double>(frames * n);
    const double c0 = c_xy(0);
    // Shear carries x momentum down the gradient: spheres moving up (Δu_y > 0) arrive from slower
    // layers, so ⟨Δu_x Δu_y⟩ < 0 (the kinetic shear stress is negative).
    EXPECT_LT(c0, 0.0);
    const analysis::ReadTable t = analysis::read_table((dir_ / "vacf.tsv").string());
    double worst = 0.0;
    for (std::size_t row = 0; row < t.rows.size(); row += 5) {
        const auto k = static_cast<std::size_t>(std::llround(column_at(t, row, "t") / interval));
        worst = std::max(worst, std::fabs(column_at(t, row, "psi_xy") - c_xy(k) / c0));
    }
    // The same products of the same velocities, but the correlator stores them in single precision
    // (2^-24 ≈ 6e-8 of each value) and sums them in single precision over at most 256 terms a lane:
    // a few 1e-7 of the sum of |terms|, itself ~4 |C_xy(0)| here (1e-8 seen). 1e-6 is the bound; a
    // wrong frame, sign or normalisation is off by O(1).
    EXPECT_LT(worst, 1e-6);
    // ψ_xy is normalised by C_xy(0) itself, so while the correlation lasts it keeps the sign of
    // C_xy(0): positive. (Normalised by the trace or by |C_xy(0)| it would turn negative.) At the
    // first lags, a few hundredths of τ, the correlation has not yet decayed: ψ_xy must stand
    // above 0 by 3 jackknife errors (one-sided 1e-3 for 10 blocks) at each of them.
    for (std::size_t row = 1; row <= 3; ++row) {
        const double psi = column_at(t, row, "psi_xy"), err = column_at(t, row, "psi_xy_err");
        EXPECT_GT(psi, 3.0 * err) << "psi_xy at t = " << column_at(t, row, "t") << ": " << psi << " ± " << err;
    }
    const double psi1 = column_at(t, 1, "psi_xy"), err1 = column_at(t, 1, "psi_xy_err");
    std::printf("psi_xy: worst %.3g against the snapshots; first lag %.4f +- %.4f; C_xy(0) = %.4f, <du_y^2> = %.4f\n",
                worst, psi1, err1, c0, yy);
}

TEST_F(EdstatShear, PxyIsTheVirialAndKineticIntegralRecomputedCollisionByCollision) {
    // The run again, in this process: the same config through the engine's public interface
    // gives the same events (the engine is deterministic and observing does not change it).
    edmd::RunConfig config = test::make_config(particles, phi, restitution, shear_rate, seed);
    config.equilibration = equilibration;
    config.production = production;
    auto sim = test::make_simulation(config);
    sim.run_collisions(config.equilibration_collisions());
    const double t0 = sim.time(), L = sim.dynamics().box_length;
    test::CollisionWatcher watcher(sim);
    test::WatchedCollision c;
    // Between collisions Σ Δu_x Δu_y falls linearly at the rate γ̇ Σ v_y², so its integral is
    // summed exactly; the virial Σ r_x Δp_y takes the contact vector of the nearest image and the
    // momentum sphere i received.
    auto sums = [&](double t) {
        double xy = 0.0, yy = 0.0;
        for (int id = 0; id < particles; ++id) {
            const edmd::Vec3 v = sim.velocity(id);
            xy += (v.x - shear_rate * (sim.position_at(id, t).y - 0.5 * L)) * v.y;
            yy += v.y * v.y;
        }
        return std::pair{xy, yy};
    };
    auto [xy, yy] = sums(t0);
    double kinetic = 0.0, virial = 0.0, last = t0;
    const std::int64_t target = sim.counters().collisions + config.production_collisions();
    while (sim.counters().collisions < target) {
        if (!watcher.step(sim, c)) continue;
        const double dt = c.time - last;
        kinetic += xy * dt - 0.5 * shear_rate * yy * dt * dt;
        virial += c.before.dr.x * c.delta_v_i.y;
        std::tie(xy, yy) = sums(c.time);
        last = c.time;
    }
    const double duration = sim.time() - t0, volume = L * L * L;
    const double pxy = (kinetic + virial) / (volume * duration);
    const analysis::ReadTable t = analysis::read_table((dir_ / "summary.tsv").string());
    ASSERT_EQ(t.rows.size(), 1u);
    // ~6×10⁴ terms of O(1) summed in another order: round-off ~1e-13 relative; 1e-9 is the bound
    // (the table prints the shortest decimal that reads back exactly).
    EXPECT_NEAR(column_at(t, 0, "Pxy"), pxy, 1e-9 * std::fabs(pxy)) << "kinetic " << kinetic << ", virial " << virial;
    // Momentum flows down the gradient: the shear stress is negative, its collisional part too.
    EXPECT_LT(pxy, 0.0);
    EXPECT_LT(virial, 0.0);
    std::printf("Pxy: table %.10g, recomputed %.10g (kinetic %.4g, virial %.4g)\n", column_at(t, 0, "Pxy"), pxy,
                kinetic / (volume * duration), virial / (volume * duration));
}
