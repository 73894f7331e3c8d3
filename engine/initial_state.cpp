#include "initial_state.hpp"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <cmath>
#include <memory>

#include "compressed_start.hpp"
#include "hard_spheres.hpp"
#include "start_file.hpp"

namespace edmd {

std::vector<Vec3> fcc_positions(int particles, double box_length) {
    const int k = static_cast<int>(std::lround(std::cbrt(particles / 4.0)));
    const double a = box_length / k;
    const Vec3 basis[4] = {{0.0, 0.0, 0.0}, {0.5, 0.5, 0.0}, {0.5, 0.0, 0.5}, {0.0, 0.5, 0.5}};
    std::vector<Vec3> out;
    out.reserve(static_cast<std::size_t>(particles));
    for (int ix = 0; ix < k; ++ix)
        for (int iy = 0; iy < k; ++iy)
            for (int iz = 0; iz < k; ++iz)
                for (const Vec3& b : basis)
                    out.push_back({a * (ix + b.x + 0.25), a * (iy + b.y + 0.25), a * (iz + b.z + 0.25)});
    return out;
}

std::vector<Vec3> initial_velocities(const std::vector<Vec3>& positions, double box_length, double shear_rate,
                                     double temperature, unsigned long seed) {
    const std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)> rng(gsl_rng_alloc(gsl_rng_mt19937), gsl_rng_free);
    gsl_rng_set(rng.get(), seed);
    std::vector<Vec3> u(positions.size());
    for (auto& ui : u) {
        ui.x = gsl_ran_gaussian(rng.get(), 1.0);
        ui.y = gsl_ran_gaussian(rng.get(), 1.0);
        ui.z = gsl_ran_gaussian(rng.get(), 1.0);
    }
    return with_temperature_and_flow(std::move(u), positions, box_length, shear_rate, temperature);
}

std::vector<Vec3> with_temperature_and_flow(std::vector<Vec3> u, const std::vector<Vec3>& positions,
                                            double box_length, double shear_rate, double temperature) {
    const std::size_t n = positions.size();
    Vec3 mean;
    for (const auto& ui : u) mean += ui;
    mean = (1.0 / static_cast<double>(n)) * mean;
    double sum2 = 0.0;
    for (auto& ui : u) {
        ui -= mean;
        sum2 += dot(ui, ui);
    }
    const double scale = std::sqrt(temperature * 3.0 * static_cast<double>(n - 1) / sum2);
    for (std::size_t i = 0; i < n; ++i) {
        u[i] = scale * u[i];
        u[i].x += shear_rate * (positions[i].y - 0.5 * box_length);
    }
    return u;
}

InitialState make_initial_state(const RunConfig& config, const std::function<void(double)>& growth_progress) {
    InitialState state;
    const double L = config.box_length();
    const auto seed = static_cast<unsigned long>(config.seed);
    const int particles = static_cast<int>(config.particles);
    if (config.start == "file") {  // the file's velocities as they are, or drawn from the seed
        StartFrame file = load_file_start(config);
        state.positions = std::move(file.positions);
        state.velocities = file.velocities.empty()
                               ? initial_velocities(state.positions, L, config.shear_rate, config.temperature, seed)
                               : std::move(file.velocities);
        return state;
    }
    if (config.start == "compressed")
        state.positions = compressed_start(particles, {L, config.growth_rate, config.temperature, seed, growth_progress}).positions;
    else
        state.positions = fcc_positions(particles, L);
    state.velocities = initial_velocities(state.positions, L, config.shear_rate, config.temperature, seed);
    return state;
}

double temperature_of(double kinetic_energy, int particles) {
    return common::temperature(kinetic_energy, particles);
}

}  // namespace edmd
