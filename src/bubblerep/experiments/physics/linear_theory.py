"""Fig. 1: the linear-theory picture of the two standing waves, as data.

Pressure-amplitude distribution of each component over x/lambda0, the
pressure antinodes, and the linear drift velocity of each component (its
sign gives the arrows of Fig. 1), all from :mod:`bubblerep.physics.linear`.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ...io import cf_attrs
from ...params import System
from ...physics import linear
from ...units import KHZ_HZ
from .settings import LinearTheorySettings


def linear_theory_dataset(system: System, settings: LinearTheorySettings) -> xr.Dataset:
    """Fig. 1's data: the linear theory's pressure profile and drift over position for the configured drive.

    Args:
        system: the physics.
        settings: the ``linear_theory`` section (the amplitudes in bar, the positions).

    Returns:
        over position x/λ0 per component: the local pressure amplitude (bar) and the linear drift
        velocity (m/s); the antinodes, resonance radii (µm) and linear equilibria.
    """
    x = np.linspace(0.0, settings.x_max_over_lambda, settings.points)
    pa = (settings.pa0_bar, settings.pa1_bar)
    profile = linear.pressure_amplitude_profile_bar(system, x, *pa)
    drift = linear.drift_velocity_m_s(system, x, *pa)
    freqs_hz = np.array([system.drive.f0_khz, system.drive.f1_khz]) * KHZ_HZ
    antinodes = linear.antinodes_over_lambda(system, settings.x_max_over_lambda)
    stable, unstable = linear.linear_equilibria(system, *pa, 0.0, settings.x_max_over_lambda)
    nan_pad = max(len(a) for a in antinodes)
    antinode_table = np.full((2, nan_pad), np.nan)
    for i, a in enumerate(antinodes):
        antinode_table[i, : len(a)] = a
    return xr.Dataset(
        {
            "pressure_amplitude": (("component", "x"), profile,
                                   cf_attrs("bar", "local pressure amplitude |PA_i sin(k_i x)|")),
            "drift_velocity": (("component", "x"), drift,
                               cf_attrs("m s-1", "linear quasi-steady drift velocity")),
            "antinode": (("component", "antinode_index"), antinode_table,
                         cf_attrs("1", "pressure antinode x/lambda0 (NaN: none)")),
            "resonance_radius": ("component", [linear.resonance_radius(f, system) * 1e6 for f in freqs_hz],
                                 cf_attrs("um", "linear resonance radius at the frequency")),
            "stable_equilibrium": ("stable", stable,
                                   cf_attrs("1", "stable linear equilibrium x/lambda0")),
            "unstable_equilibrium": ("unstable", unstable,
                                     cf_attrs("1", "unstable linear equilibrium x/lambda0")),
        },
        coords={
            "x": ("x", x, cf_attrs("1", "position x/lambda0")),
            "component": ("component", ["f0", "f1"], {"long_name": "driving component"}),
            "frequency": ("component", freqs_hz / KHZ_HZ, cf_attrs("kHz", "driving frequency")),
            "pa": ("component", list(pa), cf_attrs("bar", "pressure amplitude")),
        },
        attrs={"equilibrium_radius_um": system.bubble.equilibrium_radius_um,
               "observation_window_over_lambda": np.array(settings.observation_window_over_lambda),
               "natural_frequency_khz": linear.natural_frequency_hz(system) / KHZ_HZ},
    )
