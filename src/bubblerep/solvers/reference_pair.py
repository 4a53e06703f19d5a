"""An independent path for two coupled bubbles: the equations of :mod:`bubblerep.physics.two_bubbles` written again
in SI units (metres, seconds, pascals), the four accelerations from one NumPy linear solve, integrated by SciPy.

It shares no code with the compiled model but the parameters: a slip in the dimensionless groups, a sign or a
factor of the coupling shows as a disagreement (tests/test_two_bubbles.py). The convective pressure derivative is
not written here (the paper config's ``model.convective_pressure_derivative: false``); the liquid's velocity in the
drag follows ``model.liquid_velocity_in_drag``.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from ..params import ParameterError, System
from ..units import BAR_PA, KHZ_HZ, UM_M


def _rhs_si(t, s, system: System, pa_pa, radii_m, coupled: bool, phases_rad):
    liq, n = system.liquid, system.bubble.polytropic_exponent
    rho, c, sigma, mu = liq.density_kg_m3, liq.sound_speed_m_s, liq.surface_tension_n_m, liq.viscosity_pa_s
    p0, pv = liq.ambient_pressure_bar * BAR_PA, liq.vapour_pressure_bar * BAR_PA
    omega = 2 * np.pi * np.array([system.drive.f0_khz, system.drive.f1_khz]) * KHZ_HZ
    k = omega / c
    drag_on = 1.0 if system.model.liquid_velocity_in_drag else 0.0
    r, rdot, x, xdot = s[[0, 4]], s[[1, 5]], s[[2, 6]], s[[3, 7]]
    lhs, rhs, trans = np.zeros(2), np.zeros(2), np.zeros(2)
    for i in range(2):
        pg0 = p0 - pv + 2 * sigma / radii_m[i]
        with np.errstate(invalid="ignore"):  # a trial stage of a step that will be rejected may take R < 0
            pg = pg0 * (radii_m[i] / r[i]) ** (3 * n)
        drive = np.sum(pa_pa * np.sin(k * x[i]) * np.sin(omega * t + phases_rad))
        drive_rate = np.sum(pa_pa * omega * np.sin(k * x[i]) * np.cos(omega * t + phases_rad))
        lhs[i] = (1 - rdot[i] / c) * r[i] + 4 * mu / (rho * c)
        rhs[i] = (pg / rho * (1 + (1 - 3 * n) * rdot[i] / c) - (p0 - pv) / rho * (1 + rdot[i] / c)
                  - 2 * sigma / (rho * r[i]) - 4 * mu * rdot[i] / (rho * r[i]) - (1 + rdot[i] / c) * drive / rho
                  - r[i] / (rho * c) * drive_rate + xdot[i] ** 2 / 4 - 1.5 * (1 - rdot[i] / (3 * c)) * rdot[i] ** 2)
        liquid_velocity = drag_on * np.sum(pa_pa / (rho * c) * np.cos(k * x[i]) * np.cos(omega * t + phases_rad))
        trans[i] = (-2 / rho * np.sum(pa_pa * k * np.cos(k * x[i]) * np.sin(omega * t + phases_rad))
                    - 18 * mu * (xdot[i] - liquid_velocity) / (rho * r[i] ** 2) - 3 * rdot[i] * xdot[i] / r[i])
    # unknowns [R_a'', R_b'', x_a'', x_b'']; the coupling: radiated pressure and secondary Bjerknes force
    a = np.diag([lhs[0], lhs[1], 1.0, 1.0])
    b = np.array([rhs[0], rhs[1], trans[0], trans[1]])
    if coupled:
        d = abs(x[1] - x[0])
        towards_b = np.sign(x[1] - x[0])  # the direction from a to b
        for i, j, away in ((0, 1, -towards_b), (1, 0, towards_b)):  # away: from j toward i
            a[i, j] = r[j] ** 2 / d
            b[i] -= 2 * r[j] * rdot[j] ** 2 / d
            a[2 + i, j] = -2 * r[j] ** 2 / d**2 * away
            b[2 + i] += 4 * r[j] * rdot[j] ** 2 / d**2 * away
    acc = np.linalg.solve(a, b)
    return np.array([rdot[0], acc[0], xdot[0], acc[2], rdot[1], acc[1], xdot[1], acc[3]])


def solve_pair_reference(system: System, pa0_bar: float, pa1_bar: float, radii_um, x0_over_lambda, cycles: float,
                         coupled: bool = True, rtol: float = 1e-12, phase1_rad: float = 0.0) -> np.ndarray:
    """Two bubbles from rest, integrated in SI units by SciPy's DOP853.

    Args:
        system: the physics.
        pa0_bar, pa1_bar: the amplitudes, bar.
        radii_um: the two equilibrium radii, um.
        x0_over_lambda: the two start positions, lambda0.
        cycles: acoustic cycles of f0 to integrate.
        coupled: whether the bubbles feel each other.
        rtol: the relative tolerance (the absolute one: rtol times each component's scale).
        phase1_rad: the f1 wave's phase, rad.

    Returns:
        the end state, dimensionless as the compiled model's: [y1a, y2a, y3a, y4a, y1b, y2b, y3b, y4b].

    Raises:
        ParameterError: the convective pressure derivative is on (not written here).
    """
    if system.model.convective_pressure_derivative:
        raise ParameterError("the two-bubble reference leaves the convective pressure derivative out")
    f0 = system.drive.f0_khz * KHZ_HZ
    wavelength = system.liquid.sound_speed_m_s / f0
    radii = np.asarray(radii_um, float) * UM_M
    x0 = np.asarray(x0_over_lambda, float) * wavelength
    s0 = np.array([radii[0], 0.0, x0[0], 0.0, radii[1], 0.0, x0[1], 0.0])
    scale = np.array([radii[0], radii[0] * f0, wavelength, wavelength * f0] * 2)
    scale[4:6] = radii[1], radii[1] * f0
    pa = np.array([pa0_bar, pa1_bar]) * BAR_PA
    sol = solve_ivp(_rhs_si, (0.0, cycles / f0), s0, method="DOP853", rtol=rtol, atol=rtol * scale,
                    args=(system, pa, radii, coupled, np.array([0.0, phase1_rad])))
    if not sol.success:
        raise RuntimeError(f"the two-bubble reference failed: {sol.message}")
    end = sol.y[:, -1]
    return np.array([end[0] / radii[0], end[1] / (radii[0] * f0), end[2] / wavelength, end[3] / (wavelength * f0),
                     end[4] / radii[1], end[5] / (radii[1] * f0), end[6] / wavelength, end[7] / (wavelength * f0)])
