"""The compiled right-hand side against an independent dimensional (SI) implementation."""

import math

import numpy as np
import pytest

from bubblerep.params import System
from bubblerep.physics.model import HARMONIC, coefficients, rhs, rhs_vector


def dimensional_accelerations(system, pa_pa, t, r, rdot, x, xdot):
    """R'' and x'' (SI) straight from the paper's equations (Keller-Miksis, translation, forces)."""
    liq, bub, drv, sw = system.liquid, system.bubble, system.drive, system.model
    rho, c, sigma, mu = liq.density_kg_m3, liq.sound_speed_m_s, liq.surface_tension_n_m, liq.viscosity_pa_s
    p0, pv = liq.ambient_pressure_bar * 1e5, liq.vapour_pressure_bar * 1e5
    r0, n = bub.equilibrium_radius_um * 1e-6, bub.polytropic_exponent
    omega = [2 * math.pi * drv.f0_khz * 1e3, 2 * math.pi * drv.f1_khz * 1e3]
    k = [w / c for w in omega]

    p_ac = sum(pa * math.sin(ki * x) * math.sin(w * t) for pa, ki, w in zip(pa_pa, k, omega))
    dp_dt = sum(pa * math.sin(ki * x) * w * math.cos(w * t) for pa, ki, w in zip(pa_pa, k, omega))
    dp_dx = sum(pa * ki * math.cos(ki * x) * math.sin(w * t) for pa, ki, w in zip(pa_pa, k, omega))
    v_ex = sum(pa / (rho * c) * math.cos(ki * x) * math.cos(w * t) for pa, ki, w in zip(pa_pa, k, omega))
    if sw.convective_pressure_derivative:
        dp_dt += xdot * dp_dx
    if not sw.liquid_velocity_in_drag:
        v_ex = 0.0

    p_gas0 = p0 - pv + 2 * sigma / r0
    p_gas = p_gas0 * (r0 / r) ** (3 * n)
    dp_gas_dt = -3 * n * p_gas * rdot / r
    p_wall = p_gas + pv - 2 * sigma / r - 4 * mu * rdot / r
    # d p_wall/dt = dp_gas/dt + 2 sigma R'/R^2 - 4 mu R''/R + 4 mu R'^2/R^2: R'' is moved to the left side
    rhs_km = ((1 + rdot / c) * (p_wall - (p0 + p_ac)) / rho
              + r / (rho * c) * (dp_gas_dt + 2 * sigma * rdot / r**2 + 4 * mu * rdot**2 / r**2 - dp_dt)
              + xdot**2 / 4 - (1 - rdot / (3 * c)) * 1.5 * rdot**2)
    r_ddot = rhs_km / ((1 - rdot / c) * r + 4 * mu / (rho * c))

    volume = 4 / 3 * math.pi * r**3
    force = -volume * dp_dx - 12 * math.pi * mu * r * (xdot - v_ex)
    x_ddot = (3 * force / (2 * math.pi * rho * r**2) - 3 * rdot * xdot) / r
    return r_ddot, x_ddot


@pytest.mark.parametrize("switches", [
    {},
    {"convective_pressure_derivative": True},
    {"liquid_velocity_in_drag": False},
])
def test_rhs_matches_dimensional_equations(switches):
    system = System.from_dict({"model": switches, "liquid": {"vapour_pressure_bar": 0.023}})
    rng = np.random.default_rng(7)
    r0 = system.bubble.equilibrium_radius_um * 1e-6
    f0 = system.drive.f0_khz * 1e3
    c = system.liquid.sound_speed_m_s
    lam = system.wavelength_m
    for _ in range(200):
        pa_bar = rng.uniform(0.0, 1.0, 2)
        y = np.array([rng.uniform(0.3, 3.0), rng.uniform(-20.0, 20.0), rng.uniform(0.0, 0.5),
                      rng.uniform(-1e-3, 1e-3)])
        tau = rng.uniform(0.0, 100.0)
        coef = coefficients(system, *pa_bar)
        dy = rhs(tau, *y, coef)
        r_ddot, x_ddot = dimensional_accelerations(
            system, pa_bar * 1e5, tau / f0, y[0] * r0, y[1] * r0 * f0, y[2] * lam, y[3] * c)
        assert dy[0] == y[1] and dy[2] == y[3] and dy[4] == y[2]
        assert dy[1] == pytest.approx(r_ddot / (r0 * f0**2), rel=1e-9, abs=1e-9)
        assert dy[3] == pytest.approx(x_ddot / (c * f0), rel=1e-9, abs=1e-14)


def test_harmonic_reduction_agrees_with_general_form():
    system = System()
    rng = np.random.default_rng(3)
    for _ in range(100):
        coef = coefficients(system, *rng.uniform(0, 1, 2))
        assert coef[HARMONIC] == 1.0
        general = coef.copy()
        general[HARMONIC] = 0.0
        y = np.array([rng.uniform(0.5, 2.0), rng.uniform(-5, 5), rng.uniform(0, 0.5), rng.uniform(-1e-4, 1e-4), 0.0])
        tau = rng.uniform(0, 1000)
        np.testing.assert_allclose(rhs_vector(tau, y, coef), rhs_vector(tau, y, general), rtol=1e-11, atol=1e-11)


def test_other_frequency_ratio_uses_general_form():
    system = System.from_dict({"drive": {"f1_khz": 37.5}})
    coef = coefficients(system, 0.5, 0.5)
    assert coef[HARMONIC] == 0.0
    y = (1.2, 0.3, 0.13, 1e-5)
    tau = 0.37
    r_ddot, x_ddot = dimensional_accelerations(system, (0.5e5, 0.5e5), tau / 25e3, 1.2 * 60e-6,
                                               0.3 * 60e-6 * 25e3, 0.13 * 0.06, 1e-5 * 1500)
    dy = rhs(tau, *y, coef)
    assert dy[1] == pytest.approx(r_ddot / (60e-6 * 25e3**2), rel=1e-9)
    assert dy[3] == pytest.approx(x_ddot / (1500 * 25e3), rel=1e-9)


def test_equilibrium_is_a_fixed_point_without_driving():
    dy = rhs(0.3, 1.0, 0.0, 0.17, 0.0, coefficients(System(), 0.0, 0.0))
    assert dy[:4] == pytest.approx((0.0, 0.0, 0.0, 0.0), abs=1e-12)
