// The formulas of the hard-sphere fluid that the engine, the analysis and the study share, each
// written once (d = m = 1; docs/design.md). Each is written in the operation order its callers used
// before it moved here, so that no table changed in its last bit.
#pragma once

#include <cmath>
#include <numbers>

namespace common {

// ρ = 6φ/π: spheres per unit volume at packing fraction φ.
inline double number_density(double packing_fraction) { return 6.0 * packing_fraction / std::numbers::pi; }

// L = (N π / (6 φ))^(1/3): the edge of the cube that holds N spheres at packing fraction φ.
inline double box_length(double particles, double packing_fraction) {
    return std::cbrt(particles * std::numbers::pi / (6.0 * packing_fraction));
}

// φ = N π / (6 L³).
inline double packing_fraction(double particles, double box_length) {
    return particles * std::numbers::pi / (6.0 * box_length * box_length * box_length);
}

// Carnahan–Starling: the contact value g(1) = (1 − φ/2) / (1 − φ)³ and the compressibility factor
// Z = (1 + φ + φ² − φ³) / (1 − φ)³.
inline double carnahan_starling_contact(double phi) { return (1.0 - 0.5 * phi) / std::pow(1.0 - phi, 3); }
inline double carnahan_starling_z(double phi) { return (1 + phi + phi * phi - phi * phi * phi) / std::pow(1 - phi, 3); }

// Enskog's mean free time 1/ω, ω = 4 ρ d² g(1) √(π T), with the Carnahan–Starling g(1).
inline double enskog_mean_free_time(double packing_fraction, double temperature) {
    return 1.0 / (4.0 * number_density(packing_fraction) * carnahan_starling_contact(packing_fraction) *
                  std::sqrt(std::numbers::pi * temperature));
}

// The degrees of freedom of the fluctuating velocities, 3(N − 1): Σ Δu = 0 is conserved. The
// temperature is T = 2 E_kin / (3(N − 1)) = Σ |Δu|² / (3(N − 1)).
inline double degrees_of_freedom(double particles) { return 3.0 * (particles - 1.0); }
inline double temperature(double kinetic_energy, double particles) {
    return 2.0 * kinetic_energy / degrees_of_freedom(particles);
}

// A final state whose global Steinhardt Q6 exceeds this is a crystal (FCC 0.575; a fluid of 500
// spheres about 0.03, of 4000 about 0.02).
inline constexpr double crystallised_q6 = 0.2;

}  // namespace common
