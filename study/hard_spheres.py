#!/usr/bin/python3
"""The box's times that a tail is compared with (d = m = 1), from a run's row of the parameters table
(tables.run_parameters: box_length, sound_speed_T1 and nu_enskog_T1, which edstat computes once, in
common/hard_spheres.hpp). Hard-sphere speeds and transport coefficients scale as sqrt(T)."""
import math


def sound_crossing_time(parameters, temperature=1.0):
    """L / c: the time a sound wave takes to cross the box at temperature T."""
    return parameters['box_length'] / (parameters['sound_speed_T1'] * math.sqrt(temperature))


def enskog_kinematic_viscosity(parameters, temperature=1.0):
    """Enskog's nu = eta / (n m) at temperature T."""
    return parameters['nu_enskog_T1'] * math.sqrt(temperature)


def transverse_mode_time(parameters, nu, diffusion):
    """t_nu = L^2 / (4 pi^2 (nu + D)): the slowest transverse box mode's decay time."""
    return parameters['box_length'] ** 2 / (4 * math.pi ** 2 * (nu + diffusion))
