// edsim's virtual camera ([sample] camera_frames): its frames are the run's continuous trajectories
// and true velocities, its noise is the stated Gaussian and leaves the dynamics alone, and bad
// camera keys are refused; edstat track reads the run file.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "command.hpp"
#include "h5file.hpp"
#include "table_reader.hpp"

namespace fs = std::filesystem;
namespace h5 = common::h5;

namespace {

using test::run_status;

// A sheared fluid of 108 spheres at phi = 0.4, camera frames every 0.05 tau; snapshots every 0.5,
// which fall on every tenth frame.
std::string config(const std::string& camera) {
    return "[system]\nparticles = 108\npacking_fraction = 0.4\nstart = \"compressed\"\n[dynamics]\nrestitution = 0.9\n"
           "shear_rate = 1.0\n[run]\nseed = 5\nequilibration = 50\nproduction = 200\nblocks = 4\ncheckpoint_interval = 0\n"
           "[sample]\ninterval = 0.01\nsnapshot_interval = 0.5\n" + camera;
}

class Camera : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        std::string pattern = (fs::temp_directory_path() / "edsim_camera_XXXXXX").string();
        ASSERT_NE(mkdtemp(pattern.data()), nullptr);
        dir_ = pattern;
        for (const auto& [name, camera] :
             {std::pair{"plain", "camera_frames = 60\ncamera_interval = 0.05\n"},
              std::pair{"noisy", "camera_frames = 60\ncamera_interval = 0.05\ncamera_noise = 0.05\n"},
              std::pair{"none", ""}}) {
            std::ofstream(dir_ / (std::string(name) + ".toml")) << config(camera);
            ASSERT_EQ(run_status(std::string(EDSIM_BINARY) + " run -q " + (dir_ / (std::string(name) + ".toml")).string() +
                                 " -o " + (dir_ / (std::string(name) + ".h5")).string(), dir_),
                      0);
        }
    }
    static void TearDownTestSuite() { fs::remove_all(dir_); }
    static fs::path dir_;
};
fs::path Camera::dir_;

TEST_F(Camera, FramesAreTheContinuousTrajectoriesAndTheTrueVelocities) {
    const h5::Handle file = h5::open_file((dir_ / "plain.h5").string());
    const auto frame = h5::read_int64s(file, "/results/camera/frame"), particle = h5::read_int64s(file, "/results/camera/particle");
    const auto t = h5::read_doubles(file, "/results/camera/t");
    const auto x = h5::read_doubles(file, "/results/camera/x"), y = h5::read_doubles(file, "/results/camera/y"),
               z = h5::read_doubles(file, "/results/camera/z"), vx = h5::read_doubles(file, "/results/camera/vx");
    constexpr std::size_t n = 108, frames = 60;
    ASSERT_EQ(frame.size(), n * frames);
    const double t0 = t[0];
    for (std::size_t k = 0; k < frames; ++k) {
        EXPECT_EQ(frame[k * n], static_cast<std::int64_t>(k));
        EXPECT_EQ(particle[k * n + 7], 7);
        EXPECT_NEAR(t[k * n], t0 + 0.05 * k, 1e-9);
    }
    // Every tenth frame is a snapshot's time: there the camera's centre is the snapshot's position
    // plus its image times the box edges (rows (L, 0, 0), (tilt, L, 0), (0, 0, L)), the run file's
    // continuous trajectory.
    const auto positions = h5::read_doubles(file, "/particles/all/position/value");
    const auto images = h5::read_int64s(file, "/particles/all/image/value");
    const auto times = h5::read_doubles(file, "/particles/all/position/time");
    const auto edges = h5::read_doubles(file, "/particles/all/box/edges/value");
    const double L = std::cbrt(108 * M_PI / (6 * 0.4));
    int matched = 0;
    for (std::size_t s = 0; s < times.size(); ++s) {
        const double k = (times[s] - t0) / 0.05;
        if (std::fabs(k - std::round(k)) > 1e-6 || std::round(k) >= frames) continue;
        const std::size_t f = static_cast<std::size_t>(std::round(k));
        for (std::size_t i = 0; i < n; ++i) {
            const double* r = &positions[(s * n + i) * 3];
            const std::int64_t* image = &images[(s * n + i) * 3];
            const double tilt = edges[9 * s + 3];
            EXPECT_NEAR(x[f * n + i], r[0] + image[0] * L + image[1] * tilt, 1e-9) << "frame " << f << " sphere " << i;
            EXPECT_NEAR(y[f * n + i], r[1] + image[1] * L, 1e-9);
            EXPECT_NEAR(z[f * n + i], r[2] + image[2] * L, 1e-9);
        }
        ++matched;
    }
    EXPECT_GE(matched, 5);
    // Continuous: between frames 0.05 apart a centre moves about |v| 0.05, never by a box edge.
    double largest = 0.0;
    for (std::size_t k = 1; k < frames; ++k)
        for (std::size_t i = 0; i < n; ++i) largest = std::max(largest, std::fabs(y[k * n + i] - y[(k - 1) * n + i]));
    EXPECT_LT(largest, 0.5);
    // The velocities are those of the continuous trajectories: the x displacement between frames is
    // about the mean of the two v_x (exactly, without a collision between), also for centres that
    // have crossed the sheared boundary (y outside [0, L)), whose box copy moves γ̇L slower or faster.
    std::vector<double> misfit;
    for (std::size_t k = 1; k < frames; ++k)
        for (std::size_t i = 0; i < n; ++i) {
            const std::size_t a = (k - 1) * n + i, b = k * n + i;
            if (std::floor(y[a] / L) == 0.0 || std::floor(y[b] / L) != std::floor(y[a] / L)) continue;
            misfit.push_back(std::fabs((x[b] - x[a]) / 0.05 - 0.5 * (vx[a] + vx[b])));
        }
    ASSERT_GT(misfit.size(), 100u);
    std::nth_element(misfit.begin(), misfit.begin() + misfit.size() / 2, misfit.end());
    EXPECT_LT(misfit[misfit.size() / 2], 0.1 * L) << "median |dx/dt - v_x| of centres beyond the boundary";
}

TEST_F(Camera, NoiseIsTheStatedGaussianAndLeavesTheDynamicsAlone) {
    const h5::Handle plain = h5::open_file((dir_ / "plain.h5").string()), noisy = h5::open_file((dir_ / "noisy.h5").string());
    // The same dynamics: identical true velocities and correlator sums.
    EXPECT_EQ(h5::read_doubles(plain, "/results/camera/vx"), h5::read_doubles(noisy, "/results/camera/vx"));
    EXPECT_EQ(h5::read_doubles(plain, "/results/vacf/sum"), h5::read_doubles(noisy, "/results/vacf/sum"));
    // The centres differ by N(0, 0.05^2) per coordinate: over 3 x 6480 draws the sample mean is
    // within 4 sigma / sqrt(M) of 0 and the standard deviation within 3 % of 0.05 (4 of its errors).
    double sum = 0.0, squares = 0.0;
    std::size_t count = 0;
    for (const char* axis : {"/results/camera/x", "/results/camera/y", "/results/camera/z"}) {
        const auto a = h5::read_doubles(plain, axis), b = h5::read_doubles(noisy, axis);
        for (std::size_t k = 0; k < a.size(); ++k) {
            const double d = b[k] - a[k];
            sum += d, squares += d * d, ++count;
        }
    }
    const double mean = sum / count, sd = std::sqrt(squares / count - mean * mean);
    EXPECT_LT(std::fabs(mean), 4 * 0.05 / std::sqrt(static_cast<double>(count)));
    EXPECT_NEAR(sd, 0.05, 0.03 * 0.05);
}

TEST_F(Camera, ARunWithoutTheCameraHasNoneAndItsConfigReadsAsBefore) {
    const h5::Handle none = h5::open_file((dir_ / "none.h5").string());
    EXPECT_FALSE(h5::exists(none, "/results/camera"));
    EXPECT_EQ(h5::read_string(none, "/parameters/config").find("camera"), std::string::npos);
    std::string err;
    EXPECT_EQ(run_status(std::string(EDSTAT_BINARY) + " track " + (dir_ / "none.h5").string() + " -o " +
                         (dir_ / "none_tracks").string(), dir_, &err), 2);
    EXPECT_NE(err.find("without a camera"), std::string::npos) << err;
}

TEST_F(Camera, EdstatTrackReadsTheRunFileWithTheTrueVelocities) {
    const fs::path out = dir_ / "tracks";
    ASSERT_EQ(run_status(std::string(EDSTAT_BINARY) + " track " + (dir_ / "plain.h5").string() + " --layers 6 --max-lag 20 -o " +
                         out.string(), dir_), 0);
    const analysis::ReadTable layers = analysis::read_table((out / "layers.tsv").string());
    // Lees–Edwards: the mean flow rises by gamma-dot = 1 per d across the box, layer by layer.
    std::size_t mean_flow = 0;
    while (layers.columns[mean_flow] != "mean_flow") ++mean_flow;
    for (std::size_t k = 1; k < layers.rows.size(); ++k)
        EXPECT_NEAR(layers.rows[k][mean_flow] - layers.rows[k - 1][mean_flow], 1.0, 0.35) << "layer " << k;
    EXPECT_TRUE(fs::exists(out / "psi-layer-2.tsv"));
    const analysis::ReadTable psi = analysis::read_table((out / "psi-layer-2.tsv").string());
    EXPECT_NE(std::find(psi.columns.begin(), psi.columns.end(), "true_psi_xz"), psi.columns.end());
}

TEST_F(Camera, BadCameraKeysAreRefusedNamingThem) {
    const struct {
        std::string name, camera, message;
    } cases[] = {
        {"interval_without_frames", "camera_interval = 0.05\n", "[sample] camera_interval is read only with [sample] camera_frames > 0"},
        {"noise_too_large", "camera_frames = 10\ncamera_noise = 0.7\n", "camera_noise"},
        {"zero_interval", "camera_frames = 10\ncamera_interval = 0\n", "camera_interval"},
        {"too_many_frames", "camera_frames = 900000000\n", "at most 2 GiB"},
    };
    for (const auto& c : cases) {
        const fs::path toml = dir_ / (c.name + ".toml");
        std::ofstream(toml) << config(c.camera);
        std::string err;
        EXPECT_EQ(run_status(std::string(EDSIM_BINARY) + " run -q " + toml.string() + " -o " + (dir_ / (c.name + ".h5")).string(), dir_, &err), 2)
            << c.name << ": " << err;
        EXPECT_NE(err.find(c.message), std::string::npos) << c.name << ": " << err;
        EXPECT_FALSE(fs::exists(dir_ / (c.name + ".h5"))) << c.name;
    }
}

// The file's text after its first line (edstat's command line).
std::string after_first_line(const fs::path& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    const std::string all = text.str();
    return all.substr(all.find('\n') + 1);
}

// edstat track --noise draws the camera's own numbers: a noise-free camera with --noise sigma and
// --noise-seed the run's seed gives the tables of the camera with camera_noise = sigma, byte for byte.
TEST_F(Camera, EdstatNoiseIsTheCamerasNoise) {
    const fs::path added = dir_ / "noise-added", filmed = dir_ / "noise-filmed";
    const std::string options = " --layers 4 --max-lag 10 --blocks 4";
    ASSERT_EQ(run_status(std::string(EDSTAT_BINARY) + " track " + (dir_ / "plain.h5").string() + options +
                         " --noise 0.05 --noise-seed 5 -o " + added.string(), dir_), 0);
    ASSERT_EQ(run_status(std::string(EDSTAT_BINARY) + " track " + (dir_ / "noisy.h5").string() + options + " -o " + filmed.string(),
                         dir_), 0);
    for (const char* name : {"layers.tsv", "profile.tsv", "psi-layer-1.tsv", "msd-layer-2.tsv"})
        EXPECT_EQ(after_first_line(added / name), after_first_line(filmed / name)) << name;
}

// A channel's run file ([scene] geometry = "channel"): its walls and balances in /results/channel,
// which edstat balance reads (and refuses for a periodic run, naming it); edstat track takes the
// channel's period for its planar order without --box.
TEST_F(Camera, AChannelsRunFileHoldsItsWallsAndBalances) {
    const fs::path toml = dir_ / "channel.toml", run = dir_ / "channel.h5";
    std::ofstream(toml) << "[system]\nparticles = 500\npacking_fraction = 0.59\nstart = \"compressed\"\n[dynamics]\nrestitution = 0.9\n"
                           "[run]\nseed = 8\nequilibration = 300\nproduction = 300\ncheckpoint_interval = 0\n"
                           "[sample]\ncorrelator = \"off\"\nthermo_interval = 0.05\nsnapshot_interval = 1e9\ncamera_frames = 30\n"
                           "camera_interval = 0.02\n[scene]\ngeometry = \"channel\"\n";
    ASSERT_EQ(run_status(std::string(EDSIM_BINARY) + " run -q " + toml.string() + " -o " + run.string(), dir_), 0);
    const h5::Handle file = h5::open_file(run.string());
    const double L = std::cbrt(500 * M_PI / (6 * 0.59));
    EXPECT_NEAR(h5::read_doubles(file, "/results/channel/width").at(0), L, 1e-12);
    std::vector<hsize_t> dims;
    const auto beads = h5::read_doubles(file, "/results/channel/beads", &dims);
    ASSERT_EQ(dims.size(), 2u);
    for (std::size_t b = 0; b < dims[0]; ++b) EXPECT_EQ(beads[3 * b + 1], 0.5);  // resting on the plate
    const auto kept = h5::read_int64s(file, "/results/channel/kept");
    const auto camera_x = h5::read_doubles(file, "/results/camera/x");
    EXPECT_EQ(camera_x.size(), 30 * kept.size());
    const fs::path table = dir_ / "balance.tsv";
    ASSERT_EQ(run_status(std::string(EDSTAT_BINARY) + " balance --blocks 2 " + run.string() + " -o " + table.string(), dir_), 0);
    const analysis::ReadTable balance = analysis::read_table(table.string());
    ASSERT_EQ(balance.rows.size(), 1u);
    auto column = [&](const std::string& name) {
        std::size_t c = 0;
        while (c < balance.columns.size() && balance.columns[c] != name) ++c;
        return balance.rows[0].at(c);
    };
    EXPECT_EQ(column("weight"), static_cast<double>(kept.size()));  // N g with g = 1
    // The rates by hand from the records: two blocks, each the change over its half of the records.
    const auto time = h5::read_doubles(file, "/results/channel/balance/time");
    const auto bead = h5::read_doubles(file, "/results/channel/balance/bead_impulse");
    const auto work = h5::read_doubles(file, "/results/channel/balance/gravity_work");
    const auto lost = h5::read_doubles(file, "/results/channel/balance/dissipated");
    const std::size_t last = time.size() - 1, middle = last / 2;
    auto rate = [&](const std::vector<double>& v, std::size_t stride) {
        return 0.5 * ((v[stride * middle] - v[0]) / (time[middle] - time[0]) +
                      (v[stride * last] - v[stride * middle]) / (time[last] - time[middle]));
    };
    EXPECT_NEAR(column("wall_force"), rate(bead, 3), 1e-9 * std::fabs(rate(bead, 3)));
    EXPECT_NEAR(column("gravity_power"), rate(work, 1), 1e-9 * std::fabs(rate(work, 1)));
    EXPECT_NEAR(column("dissipation"), rate(lost, 1), 1e-9 * std::fabs(rate(lost, 1)));
    std::string err;
    EXPECT_EQ(run_status(std::string(EDSTAT_BINARY) + " balance " + (dir_ / "plain.h5").string() + " -o " +
                         (dir_ / "no-balance.tsv").string(), dir_, &err), 2);
    EXPECT_NE(err.find("plain.h5: no /results/channel"), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(dir_ / "no-balance.tsv"));
    const fs::path tracks = dir_ / "channel-tracks";
    ASSERT_EQ(run_status(std::string(EDSTAT_BINARY) + " track " + run.string() + " --layers 4 --max-lag 5 --blocks 3 -o " +
                         tracks.string(), dir_), 0);
    std::ifstream in(tracks / "layers.tsv");
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_NE(text.str().find("periodic of length"), std::string::npos);
}

}  // namespace
