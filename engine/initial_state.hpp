// The starting state: an FCC lattice filling the box (the paper's), or a disordered packing grown
// from random positions (start = "compressed", compressed_start.hpp); Gaussian velocities from the
// seed, total (fluctuating) momentum removed, rescaled to the temperature asked for, plus the mean
// shear flow when there is one. Or a frame of a file (start = "file", start_file.hpp), with its
// own velocities when it has them.
#pragma once

#include <functional>
#include <vector>

#include "config.hpp"
#include "simulation.hpp"
#include "vec3.hpp"

namespace edmd {

struct InitialState {
    std::vector<Vec3> positions;
    std::vector<Vec3> velocities;
};

// N = 4k³ sites of a face-centred cubic lattice of k³ cubic cells, shifted by a quarter cell so no
// site sits on a cell-list boundary.
std::vector<Vec3> fcc_positions(int particles, double box_length);

// Velocities v = Δu + γ̇ (y − L/2) e_x with Δu Gaussian (GSL mt19937 + gsl_ran_gaussian, three
// draws per particle in index order), Σ Δu = 0 and Σ |Δu|² / (3(N − 1)) = T0 exactly.
std::vector<Vec3> initial_velocities(const std::vector<Vec3>& positions, double box_length, double shear_rate,
                                     double temperature, unsigned long seed);

// Δu less its mean, scaled so that Σ |Δu|² / (3(N − 1)) = T0 exactly, plus γ̇ (y − L/2) e_x.
std::vector<Vec3> with_temperature_and_flow(std::vector<Vec3> u, const std::vector<Vec3>& positions,
                                            double box_length, double shear_rate, double temperature);

// `growth_progress` is handed to the compressed start (see Compression::progress).
InitialState make_initial_state(const RunConfig& config, const std::function<void(double)>& growth_progress = {});

// Temperature from fluctuating velocities with 3(N − 1) degrees of freedom (Σ Δu = 0 is conserved).
double temperature_of(double kinetic_energy, int particles);

}  // namespace edmd
