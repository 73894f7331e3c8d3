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

// The adiabatic sound speed of the Carnahan–Starling fluid, c² = T [d(φZ)/dφ + (2/3) Z²] (P = ρTZ,
// c_v = 3/2), with d(φZ)/dφ = (1 + 4φ + 4φ² − 4φ³ + φ⁴) / (1 − φ)⁴. Given here at T = 1: every
// hard-sphere speed scales as √T.
inline double sound_speed_at_unit_temperature(double phi) {
    const double z = carnahan_starling_z(phi);
    const double d_phi_z = (1 + 4 * phi + 4 * phi * phi - 4 * phi * phi * phi + phi * phi * phi * phi) / std::pow(1 - phi, 4);
    return std::sqrt(d_phi_z + 2.0 / 3.0 * z * z);
}

// Enskog's kinematic viscosity ν = η / (ρ m) of the dense hard-sphere fluid (Chapman & Cowling),
// η = η₀ [1/g + 0.8 (4φ) + 0.7614 (4φ)² g], η₀ = 1.016 (5/16) √(T/π), g = g(1) of
// Carnahan–Starling. At T = 1: ν scales as √T.
inline double enskog_kinematic_viscosity_at_unit_temperature(double phi) {
    const double g = carnahan_starling_contact(phi);
    const double eta0 = 1.016 * 5.0 / 16.0 / std::sqrt(std::numbers::pi);
    const double y = 4.0 * phi;
    return eta0 * (1.0 / g + 0.8 * y + 0.7614 * y * y * g) / number_density(phi);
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
