#!/usr/bin/python3
"""Formulas of the hard-sphere fluid the report and the tails analysis compare with (d = m = 1)."""
import math


def carnahan_starling(phi):
    return (1 + phi + phi * phi - phi ** 3) / (1 - phi) ** 3


def sound_crossing_time(phi, particles, temperature=1.0):
    """L / c: the time a sound wave takes to cross the box, with the adiabatic sound speed of the
    Carnahan-Starling fluid, c^2 = T [d(phi Z)/d phi + (2/3) Z^2] (hard spheres: P = rho T Z, c_v = 3/2)."""
    h = 1e-6
    d_phi_z = ((phi + h) * carnahan_starling(phi + h) - (phi - h) * carnahan_starling(phi - h)) / (2 * h)
    c = math.sqrt(temperature * (d_phi_z + 2.0 / 3.0 * carnahan_starling(phi) ** 2))
    return box_length(phi, particles) / c


def box_length(phi, particles):
    return (particles * math.pi / (6 * phi)) ** (1 / 3)


def enskog_kinematic_viscosity(phi, temperature=1.0):
    """nu = eta / (n m) of Enskog's dense hard-sphere fluid (Chapman & Cowling; d = m = 1):
    eta = eta_0 [1/g + 0.8 (4 phi) + 0.7614 (4 phi)^2 g], eta_0 = 1.016 (5/16) sqrt(T / pi),
    g the Carnahan-Starling contact value (1 - phi/2) / (1 - phi)^3."""
    g = (1 - phi / 2) / (1 - phi) ** 3
    eta0 = 1.016 * 5 / 16 * math.sqrt(temperature / math.pi)
    y = 4 * phi
    return eta0 * (1 / g + 0.8 * y + 0.7614 * y * y * g) / (6 * phi / math.pi)


def transverse_mode_time(phi, particles, nu, diffusion):
    """t_nu = L^2 / (4 pi^2 (nu + D)): the slowest transverse box mode's decay time."""
    return box_length(phi, particles) ** 2 / (4 * math.pi ** 2 * (nu + diffusion))
