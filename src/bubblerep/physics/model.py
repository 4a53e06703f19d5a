"""The dimensionless Keller-Miksis + translational model, compiled with numba.

Equations, dimensionless groups and the legend of the coefficient names: ``docs/model.md``.

State: ``y1 = R/R0``, ``y2 = y1'``, ``y3 = x/lambda0``, ``y4 = y3'`` with
``' = d/dtau``, ``tau = t f0``. The right-hand side also returns ``y3`` as the
derivative of a fifth, auxiliary component (the running integral of the
position) so that per-cycle mean positions come out exact to solver tolerance.

The coefficients live in one float64 vector (layout below, built by
:func:`coefficients`). Model switches are folded into the coefficients
(a switched-off term has a zero coefficient), so the compiled code has no
branch but the one choosing the trigonometric reduction for ``f1 = 2 f0``.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from ..params import ParameterError
from ..units import BAR_PA, KHZ_HZ, UM_M

# Layout of the coefficient vector (indices are compile-time constants in numba).
C0, C1, C2, C3, C4, C7, C7_3, C4C7, C11, DRAG, N3 = range(11)
A0, A1 = 11, 12  # a_i = 2 pi f_i / f0
Q0, Q1 = 13, 14  # acoustic pressure in Keller-Miksis
AQ0, AQ1 = 15, 16  # a_i Q_i: the time derivative of the acoustic pressure
XQ0, XQ1 = 17, 18  # a_i Q_i if the convective term is on, else 0
B0, B1 = 19, 20  # 4 pi nu_i Pi_i: primary Bjerknes force
V0, V1 = 21, 22  # Pi_i if v_ex enters the drag, else 0
HARMONIC = 23  # 1.0 if f1 == 2 f0 (trigonometric reduction), else 0.0
NCOEF = 24

def coefficients(system, pa0_bar, pa1_bar, radius_um=None) -> np.ndarray:
    """Dimensionless coefficients of a :class:`~bubblerep.params.System`, one row per amplitude pair.

    ``pa0_bar``/``pa1_bar`` are scalars or equal-length arrays (bar, >= 0, else a
    :class:`~bubblerep.params.ParameterError`). ``radius_um``: the bubble's equilibrium radius
    per row (a scalar or an array like the amplitudes, um, > 0); default the system's. Shape
    ``(NCOEF,)`` for scalars, else ``(n, NCOEF)``.
    """
    scalar = np.ndim(pa0_bar) == 0 and np.ndim(pa1_bar) == 0 and np.ndim(radius_um) == 0
    radius = system.bubble.equilibrium_radius_um if radius_um is None else radius_um
    pa0, pa1, radius = np.broadcast_arrays(np.atleast_1d(np.asarray(pa0_bar, float)),
                                           np.atleast_1d(np.asarray(pa1_bar, float)),
                                           np.atleast_1d(np.asarray(radius, float)))
    for key, pa in (("pa0_bar", pa0), ("pa1_bar", pa1)):
        bad = ~np.isfinite(pa) | (pa < 0)
        if bad.any():
            raise ParameterError(f"{key} = {float(pa[bad][0])!r} is out of range: must be >= 0.0 bar")
    bad = ~np.isfinite(radius) | (radius <= 0)
    if bad.any():
        raise ParameterError(f"radius_um = {float(radius[bad][0])!r} is out of range: must be > 0 um")
    table = _coefficient_table(system, pa0, pa1, radius)
    return table[0] if scalar else table


def _coefficient_table(system, pa0_bar: np.ndarray, pa1_bar: np.ndarray, radius_um: np.ndarray) -> np.ndarray:
    liq, bub, drv, sw = system.liquid, system.bubble, system.drive, system.model
    rho, c, sigma, mu = liq.density_kg_m3, liq.sound_speed_m_s, liq.surface_tension_n_m, liq.viscosity_pa_s
    p0, pv = liq.ambient_pressure_bar * BAR_PA, liq.vapour_pressure_bar * BAR_PA
    r0, n = np.asarray(radius_um, float) * UM_M, bub.polytropic_exponent  # r0: one per row
    f0 = drv.f0_khz * KHZ_HZ
    nu = np.array([1.0, drv.f1_khz / drv.f0_khz])
    period, wavelength = 1.0 / f0, c / f0
    pg0 = p0 - pv + 2.0 * sigma / r0

    pa = np.stack([np.asarray(pa0_bar, float), np.asarray(pa1_bar, float)], axis=-1) * BAR_PA
    q = pa * period**2 / (rho * r0[:, None] ** 2)
    pi_ = pa / (rho * c**2)
    a = 2.0 * np.pi * nu

    table = np.zeros((pa.shape[0], NCOEF))
    table[:, C0] = pg0 * period**2 / (rho * r0**2)
    table[:, C1] = (1.0 - 3.0 * n) * pg0 * period / (rho * c * r0)
    table[:, C2] = (p0 - pv) * period**2 / (rho * r0**2)
    table[:, C3] = 2.0 * sigma * period**2 / (rho * r0**3)
    table[:, C4] = 4.0 * mu * period / (rho * r0**2)
    table[:, C7] = r0 * f0 / c
    table[:, C7_3] = table[:, C7] / 3.0
    table[:, C4C7] = table[:, C4] * table[:, C7]
    table[:, C11] = (wavelength / (2.0 * r0)) ** 2
    table[:, DRAG] = 18.0 * mu * period / (rho * r0**2)
    table[:, N3] = 3.0 * n
    table[:, [A0, A1]] = a
    table[:, [Q0, Q1]] = q
    table[:, [AQ0, AQ1]] = a * q
    table[:, [XQ0, XQ1]] = a * q * float(sw.convective_pressure_derivative)
    table[:, [B0, B1]] = 4.0 * np.pi * nu * pi_
    table[:, [V0, V1]] = pi_ * float(sw.liquid_velocity_in_drag)
    table[:, HARMONIC] = float(drv.f1_khz == 2.0 * drv.f0_khz)
    return table


@numba.njit(cache=True, inline="always")
def field_trig(tau, y3, c):
    """sin/cos of a_i*y3 and a_i*tau for both components: 4 calls if f1 = 2 f0, else 8."""
    if c[HARMONIC] > 0.5:
        sx0, cx0 = math.sin(c[A0] * y3), math.cos(c[A0] * y3)
        st0, ct0 = math.sin(c[A0] * tau), math.cos(c[A0] * tau)
        # sin 2a = 2 sin a cos a, cos 2a = 1 - 2 sin^2 a
        sx1, cx1 = 2.0 * sx0 * cx0, 1.0 - 2.0 * sx0 * sx0
        st1, ct1 = 2.0 * st0 * ct0, 1.0 - 2.0 * st0 * st0
    else:
        sx0, cx0 = math.sin(c[A0] * y3), math.cos(c[A0] * y3)
        st0, ct0 = math.sin(c[A0] * tau), math.cos(c[A0] * tau)
        sx1, cx1 = math.sin(c[A1] * y3), math.cos(c[A1] * y3)
        st1, ct1 = math.sin(c[A1] * tau), math.cos(c[A1] * tau)
    return sx0, cx0, st0, ct0, sx1, cx1, st1, ct1


@numba.njit(cache=True, inline="always")
def radial_terms(y1, y2, y4, c, trig):
    """The Keller-Miksis equation as D y2' = N (:func:`rhs`'s legend).

    Args:
        y1, y2, y4: R/R0, its tau-derivative, the tau-derivative of x/lambda0.
        c: the coefficient vector (NCOEF float64).
        trig: :func:`field_trig` at the bubble's time and position.

    Returns:
        (N, D), dimensionless.
    """
    sx0, cx0, st0, ct0, sx1, cx1, st1, ct1 = trig
    inv_y1 = 1.0 / y1
    c7y2 = c[C7] * y2
    numerator = (
        (c[C0] + c[C1] * y2) * y1 ** (-c[N3])
        - c[C2] * (1.0 + c7y2)
        - (c[C3] + c[C4] * y2) * inv_y1
        - 1.5 * (1.0 - c[C7_3] * y2) * y2 * y2
        - (1.0 + c7y2) * (c[Q0] * sx0 * st0 + c[Q1] * sx1 * st1)
        - c[C7] * y1 * (c[AQ0] * sx0 * ct0 + c[AQ1] * sx1 * ct1)
        - c[C7] * y1 * y4 * (c[XQ0] * cx0 * st0 + c[XQ1] * cx1 * st1)
        + c[C11] * y4 * y4
    )
    return numerator, y1 * (1.0 - c7y2) + c[C4C7]


@numba.njit(cache=True, inline="always")
def translational_acceleration(y1, y2, y4, c, trig):
    """y4' of :func:`rhs`: the primary Bjerknes force, the drag on the velocity relative to the liquid, added mass.

    Args:
        y1, y2, y4: R/R0, its tau-derivative, the tau-derivative of x/lambda0.
        c: the coefficient vector (NCOEF float64).
        trig: :func:`field_trig` at the bubble's time and position.

    Returns:
        y4', dimensionless.
    """
    sx0, cx0, st0, ct0, sx1, cx1, st1, ct1 = trig
    inv_y1 = 1.0 / y1
    bjerknes = c[B0] * cx0 * st0 + c[B1] * cx1 * st1
    liquid_velocity = c[V0] * cx0 * ct0 + c[V1] * cx1 * ct1
    return -bjerknes - c[DRAG] * inv_y1 * inv_y1 * (y4 - liquid_velocity) - 3.0 * y2 * y4 * inv_y1


@numba.njit(cache=True)
def rhs(tau, y1, y2, y3, y4, c):
    """Derivatives (y1', y2', y3', y4', z') with z' = y3; scalars in, a 5-tuple out.

    With s_xi = sin(a_i y3), c_xi = cos(a_i y3), s_ti = sin(a_i tau), c_ti = cos(a_i tau) (i = 0, 1;
    a_i = 2 pi f_i / f0) and the coefficients of :func:`coefficients` (``c[NAME]``, legend in
    docs/model.md), the radial equation (Keller-Miksis) is y2' = N / D with

        N = (C0 + C1 y2) y1^(-3n) - C2 (1 + C7 y2) - (C3 + C4 y2) / y1 - 1.5 (1 - C7/3 y2) y2^2
            - (1 + C7 y2) sum_i Q_i s_xi s_ti - C7 y1 sum_i a_i Q_i s_xi c_ti
            - C7 y1 y4 sum_i XQ_i c_xi s_ti + C11 y4^2,
        D = y1 (1 - C7 y2) + C4 C7,

    and the translational one (primary Bjerknes force, Levich drag on the velocity relative to the
    liquid's acoustic velocity v_ex = sum_i V_i c_xi c_ti, added mass)

        y4' = -sum_i B_i c_xi s_ti - DRAG (y4 - v_ex) / y1^2 - 3 y2 y4 / y1.

    Args:
        tau: time in acoustic cycles of f0.
        y1, y2, y3, y4: R/R0, its tau-derivative, x/lambda0, its tau-derivative.
        c: the coefficient vector (NCOEF float64).

    Returns:
        (y1', y2', y3', y4', z'), z the running integral of y3 (per-cycle mean positions).
    """
    trig = field_trig(tau, y3, c)
    numerator, denominator = radial_terms(y1, y2, y4, c, trig)
    return y2, numerator / denominator, y4, translational_acceleration(y1, y2, y4, c, trig), y3


@numba.njit(cache=True)
def rhs_vector(tau, y, c):
    """:func:`rhs` on a state array ``[y1, y2, y3, y4, z]`` (the SciPy reference path)."""
    d = rhs(tau, y[0], y[1], y[2], y[3], c)
    out = np.empty(5)
    for i in range(5):
        out[i] = d[i]
    return out
