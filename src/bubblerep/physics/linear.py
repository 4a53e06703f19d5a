"""Linear theory of the bubble in the standing waves (docs/model.md): resonance, Bjerknes force, drift.

All inputs and outputs are SI unless the name says otherwise (``x_over_lambda``
is in units of lambda0 = c / f0, ``pa_bar`` in bar). Each function takes the
:class:`~bubblerep.params.System` so that nothing here holds a constant.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import quad
from scipy.optimize import brentq

from ..params import Liquid, System
from ..units import BAR_PA, KHZ_HZ, UM_M


def _stiffness_pa(liquid: Liquid, polytropic_exponent: float, radius_m):
    """K = 3n (P0 - p_v + 2 sigma/R) - 2 sigma/R: the linearised restoring pressure."""
    p_gas = liquid.ambient_pressure_bar * BAR_PA - liquid.vapour_pressure_bar * BAR_PA
    laplace = 2.0 * liquid.surface_tension_n_m / radius_m
    return 3.0 * polytropic_exponent * (p_gas + laplace) - laplace


def natural_frequency_hz(system: System, radius_m: float | None = None) -> float:
    """Linear natural frequency of radial oscillation (surface tension included), Hz."""
    r = system.bubble.equilibrium_radius_um * UM_M if radius_m is None else radius_m
    k = _stiffness_pa(system.liquid, system.bubble.polytropic_exponent, r)
    return math.sqrt(k / (system.liquid.density_kg_m3 * r * r)) / (2.0 * math.pi)


def resonance_radius(f_hz: float, system: System | None = None) -> float:
    """Equilibrium radius (m) whose linear natural frequency is ``f_hz`` (paper: 131 um at 25 kHz)."""
    system = system or System()
    if not f_hz > 0:
        raise ValueError(f"f_hz = {f_hz!r} must be > 0")
    return brentq(lambda r: natural_frequency_hz(system, r) - f_hz, 1e-7, 1e-1, xtol=1e-15, rtol=1e-13)


def _components(system: System):
    """(angular frequency, wavenumber) of both components, rad/s and rad/m."""
    c = system.liquid.sound_speed_m_s
    omega = [2.0 * math.pi * f * KHZ_HZ for f in (system.drive.f0_khz, system.drive.f1_khz)]
    return [(w, w / c) for w in omega]


def bjerknes_force_n(system: System, x_over_lambda, pa0_bar: float, pa1_bar: float) -> np.ndarray:
    """Time-averaged primary Bjerknes force of each component, shape ``(2, *x.shape)``, N.

    ``<F_i> = -pi R0^3 Re(H_i) PA_i^2 k_i sin(2 k_i x)`` with the damped linear
    response ``H_i`` (viscosity and radiation); the cross term of f0 and f1
    averages to zero.
    """
    r0 = system.bubble.equilibrium_radius_um * UM_M
    x_m = np.asarray(x_over_lambda, float) * system.wavelength_m
    forces = []
    for (omega, k), pa_bar in zip(_components(system), (pa0_bar, pa1_bar)):
        response = radial_response_per_pa(system, r0, omega)
        pa = pa_bar * BAR_PA
        forces.append(-math.pi * r0**3 * response.real * pa**2 * k * np.sin(2.0 * k * x_m))
    return np.stack(forces)


def radial_response_per_pa(system: System, radius_m: float, omega: float) -> complex:
    """The damped linear response H of R/R0 - 1 to a driving pressure p e^(i omega t) (viscosity and radiation):
    (R/R0 - 1) = H p, in 1/Pa.

    Args:
        system: the liquid and the gas.
        radius_m: the equilibrium radius, m.
        omega: the angular frequency, rad/s.

    Returns:
        H, complex, 1/Pa.
    """
    liq = system.liquid
    rho, c, mu = liq.density_kg_m3, liq.sound_speed_m_s, liq.viscosity_pa_s
    k_stiff = _stiffness_pa(liq, system.bubble.polytropic_exponent, radius_m)
    radiation = 1.0 + 1j * omega * radius_m / c
    return -radiation / (radiation * (k_stiff + 4j * mu * omega) - rho * omega**2 * radius_m**2)


def secondary_bjerknes_force_n(system: System, radii_um, x_over_lambda, pa0_bar: float, pa1_bar: float) -> float:
    """The time-averaged secondary Bjerknes force between two bubbles, -rho <V_a' V_b'> / (4 pi D^2), N: negative
    pulls them together (in phase), positive pushes them apart (antiphase). Each volume rate from the bubble's own
    linear response at each frequency to the local pressure (the other bubble's field left out); the
    two frequencies' cross terms average to zero.

    Args:
        system: the physics.
        radii_um: the two equilibrium radii, um.
        x_over_lambda: the two positions, lambda0.
        pa0_bar, pa1_bar: the amplitudes, bar.

    Returns:
        the force along the line between them, N (positive: repulsion).
    """
    radii = np.asarray(radii_um, float) * UM_M
    x_m = np.asarray(x_over_lambda, float) * system.wavelength_m
    distance = abs(x_m[1] - x_m[0])
    correlation = 0.0  # <V_a' V_b'>, m^6/s^2
    for (omega, k), pa_bar in zip(_components(system), (pa0_bar, pa1_bar)):
        eps = [radial_response_per_pa(system, r, omega) * pa_bar * BAR_PA * math.sin(k * x) for r, x in zip(radii, x_m)]
        correlation += 0.5 * (4.0 * math.pi) ** 2 * radii[0] ** 3 * radii[1] ** 3 * omega**2 * (
            eps[0] * np.conj(eps[1])).real
    return -system.liquid.density_kg_m3 * correlation / (4.0 * math.pi * distance**2)


def relative_drift_lambda_per_cycle(system: System, radii_um, x_over_lambda, pa0_bar: float, pa1_bar: float) -> float:
    """How fast the secondary Bjerknes force alone changes the bubbles' distance, each bubble at its Levich drag
    balance F / (12 pi mu R0): lambda0 per acoustic cycle of f0 (negative: they close in).

    Args:
        system: the physics.
        radii_um, x_over_lambda: the two bubbles' radii (um) and positions (lambda0).
        pa0_bar, pa1_bar: the amplitudes, bar.

    Returns:
        d(D / lambda0) / d(cycles).
    """
    force = secondary_bjerknes_force_n(system, radii_um, x_over_lambda, pa0_bar, pa1_bar)
    mobility = sum(1.0 / (12.0 * math.pi * system.liquid.viscosity_pa_s * r * UM_M) for r in radii_um)
    return force * mobility / system.liquid.sound_speed_m_s


def drift_velocity_m_s(system: System, x_over_lambda, pa0_bar: float, pa1_bar: float) -> np.ndarray:
    """Quasi-steady drift velocity of each component, ``<F_i> / (12 pi mu R0)``, shape ``(2, ...)``, m/s.

    Sum over the first axis for the total drift.
    """
    r0 = system.bubble.equilibrium_radius_um * UM_M
    return bjerknes_force_n(system, x_over_lambda, pa0_bar, pa1_bar) / (
        12.0 * math.pi * system.liquid.viscosity_pa_s * r0)


def drift_lambda_per_cycle(system: System, x_over_lambda, pa0_bar: float, pa1_bar: float) -> np.ndarray:
    """Total linear drift in lambda0 per acoustic cycle of f0 (u / (lambda0 f0) = u / c)."""
    u = drift_velocity_m_s(system, x_over_lambda, pa0_bar, pa1_bar).sum(axis=0)
    return u / system.liquid.sound_speed_m_s


def pressure_amplitude_profile_bar(system: System, x_over_lambda, pa0_bar: float, pa1_bar: float) -> np.ndarray:
    """Local pressure amplitude |PA_i sin(k_i x)| of each component, shape ``(2, ...)``, bar."""
    x = np.asarray(x_over_lambda, float)
    nu1 = system.drive.f1_khz / system.drive.f0_khz
    return np.stack([np.abs(pa0_bar * np.sin(2.0 * np.pi * x)), np.abs(pa1_bar * np.sin(2.0 * np.pi * nu1 * x))])


def antinodes_over_lambda(system: System, x_max_over_lambda: float = 0.5) -> list[np.ndarray]:
    """Pressure antinodes of each component in [0, x_max] (x/lambda0): (2m+1) / (4 nu_i)."""
    out = []
    for nu in (1.0, system.drive.f1_khz / system.drive.f0_khz):
        m = np.arange(0, int(np.ceil(2.0 * nu * x_max_over_lambda)) + 1)
        x = (2 * m + 1) / (4.0 * nu)
        out.append(x[x <= x_max_over_lambda + 1e-12])
    return out


def linear_equilibria(system: System, pa0_bar: float, pa1_bar: float, x_min_over_lambda: float = 0.0,
                      x_max_over_lambda: float = 0.5, n_grid: int = 4001) -> tuple[np.ndarray, np.ndarray]:
    """Zeros of the total linear drift in (x_min, x_max), split into (stable, unstable).

    Stable: du/dx < 0 (the drift points towards the zero from both sides).
    Zeros on the interval ends (the nodes and antinodes at x = 0, 0.25, 0.5)
    are included when the grid lands on them.
    """
    def u(x):
        return float(drift_lambda_per_cycle(system, x, pa0_bar, pa1_bar))

    grid = np.linspace(x_min_over_lambda, x_max_over_lambda, n_grid)
    values = drift_lambda_per_cycle(system, grid, pa0_bar, pa1_bar)
    scale = np.max(np.abs(values)) or 1.0
    zeros = []
    for i in range(n_grid - 1):
        a, b = values[i], values[i + 1]
        if abs(a) <= 1e-12 * scale:
            zeros.append(grid[i])
        elif a * b < 0:
            zeros.append(brentq(u, grid[i], grid[i + 1], xtol=1e-14))
    if abs(values[-1]) <= 1e-12 * scale:
        zeros.append(grid[-1])
    zeros = np.array(zeros)
    h = 1e-6
    slope = np.array([(u(min(z + h, x_max_over_lambda)) - u(max(z - h, x_min_over_lambda))) for z in zeros])
    return zeros[slope < 0], zeros[slope > 0]


def travel_cycles(drift, x0_over_lambda: float, x_end_over_lambda: float, check_points: int = 2001) -> float:
    """Acoustic cycles to move from x0 to x_end under dx/dt = drift(x): the integral of dx / drift(x).

    ``drift``: x/lambda0 (array) -> velocity in lambda0 per cycle of f0 (e.g. the linear drift of
    :func:`drift_lambda_per_cycle` at a controller's amplitudes). ``inf`` where the drift does not
    point from x0 toward x_end on the whole way (checked on ``check_points`` points): a linear
    equilibrium, or a push the wrong way, stops the bubble before x_end (also at x0 itself: a bubble
    at rest on an equilibrium stays there).
    """
    if x_end_over_lambda == x0_over_lambda:
        return 0.0
    direction = math.copysign(1.0, x_end_over_lambda - x0_over_lambda)
    toward = np.asarray(drift(np.linspace(x0_over_lambda, x_end_over_lambda, check_points))) * direction
    # a drift zero to rounding (sin(2 pi) at an antinode is 2e-16, not 0) is an equilibrium too
    if not np.all(toward > 1e-9 * np.abs(toward).max(initial=0.0)) or not toward.max(initial=0.0) > 0:
        return math.inf
    cycles, _ = quad(lambda x: 1.0 / float(np.asarray(drift(np.array([x])))[0]), x0_over_lambda,
                     x_end_over_lambda, limit=200, epsrel=1e-10)
    return cycles
