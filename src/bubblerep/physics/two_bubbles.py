"""Two coupled bubbles in the same standing wave: each bubble's Keller-Miksis and translational equations
(:mod:`bubblerep.physics.model`), coupled through the pressure each radiates, compiled with numba.

Per bubble the state is the single bubble's, ``[y1 = R/R0, y2 = y1', y3 = x/lambda0, y4 = y3', z]`` (z the running
integral of y3), each radius scaled by its own R0; the pair's state is bubble a's five then bubble b's. With
delta = |y3b - y3a| (the separation in lambda0) and e = sign(y3b - y3a), the coupling adds, to the leading
order in 1/delta of each equation (incompressible and instantaneous: D well below lambda1 / 2 pi):

* to bubble i's radial equation the pressure of bubble j's radiated field, -(R_j^2 R_j'' + 2 R_j R_j'^2) / D
  (per unit density, divided by R0i^2 f0^2):

      D_i y2i' + K_ij y1j^2 y2j' / delta = N_i - 2 K_ij y1j y2j^2 / delta,   K_ij = R0j^3 / (R0i^2 lambda0);

* to its translational equation the secondary Bjerknes force, -V_i grad p_j = rho V_i (R_j^2 R_j')' / D^2 toward
  i from j, over the added mass rho V_i / 2 (the form the primary force takes in the single-bubble model):

      y4i' += T_j (2 y1j y2j^2 + y1j^2 y2j') / delta^2 * (-e for a, +e for b),   T_j = 2 (R0j / lambda0)^3.

The two radial accelerations are implicit in each other: a 2 x 2 linear system, solved in closed form per call.
Averaged over a period, the force is -rho <V_i' V_j'> / (4 pi D^2) toward j: attraction in phase, repulsion in
antiphase (the linear-theory check). Bubbles that touch (D <= R_a + R_b) are the solver's to stop
(:func:`touching`). docs/model.md gives the equations and their range.
"""

from __future__ import annotations

import numba
import numpy as np

from ..units import UM_M
from .model import coefficients, field_trig, radial_terms, translational_acceleration

# the coupling's coefficient vector (and the f1 wave's phase, which only the pair takes)
K_AB, K_BA, T_A, T_B, R0A_L, R0B_L = range(6)  # R0i_L = R0i / lambda0 (the touching test)
PHASE_COS, PHASE_SIN = 6, 7  # cos and sin of the f1 wave's phase phi1: p1 ~ sin(k1 x) sin(omega1 t + phi1)
NCOUPLING = 8


def pair_coefficients(system, pa0_bar, pa1_bar, radius_a_um, radius_b_um, coupled: bool = True, phase1_rad=0.0):
    """Each bubble's coefficient vector and the coupling's, for one pair or one per row.

    Args:
        system: the physics (:class:`~bubblerep.params.System`).
        pa0_bar, pa1_bar: the amplitudes, bar (scalars, or equal-length arrays).
        radius_a_um, radius_b_um: the bubbles' equilibrium radii, um (scalars or arrays like the amplitudes).
        coupled: False zeroes the coupling (each bubble then follows the single-bubble model).
        phase1_rad: the f1 wave's phase, rad (a scalar, or an array like the amplitudes): 0 is the single
            bubble's field.

    Returns:
        (bubble a's, bubble b's :func:`~bubblerep.physics.model.coefficients`, the coupling's NCOUPLING values):
        vectors for scalars, else one row per pair.
    """
    ca = coefficients(system, pa0_bar, pa1_bar, radius_um=radius_a_um)
    cb = coefficients(system, pa0_bar, pa1_bar, radius_um=radius_b_um)
    wavelength = system.liquid.sound_speed_m_s / (system.drive.f0_khz * 1e3)
    shape = ca.shape[:-1]
    ra, rb = (np.broadcast_to(np.asarray(r, float) * UM_M / wavelength, shape) for r in (radius_a_um, radius_b_um))
    on = 1.0 if coupled else 0.0
    k = np.zeros(shape + (NCOUPLING,))
    k[..., K_AB], k[..., K_BA] = on * rb**3 / ra**2, on * ra**3 / rb**2
    k[..., T_A], k[..., T_B] = on * 2.0 * ra**3, on * 2.0 * rb**3
    k[..., R0A_L], k[..., R0B_L] = ra, rb
    phase = np.broadcast_to(np.asarray(phase1_rad, float), shape)
    k[..., PHASE_COS], k[..., PHASE_SIN] = np.cos(phase), np.sin(phase)
    return ca, cb, k


@numba.njit(cache=True, inline="always")
def phased(trig, k):
    """:func:`~bubblerep.physics.model.field_trig` with the f1 wave's time factors shifted by its phase:
    sin(a1 tau + phi1) and cos(a1 tau + phi1) (exact for phi1 = 0: a product by 1 and a sum with 0)."""
    sx0, cx0, st0, ct0, sx1, cx1, st1, ct1 = trig
    c, s = k[PHASE_COS], k[PHASE_SIN]
    return sx0, cx0, st0, ct0, sx1, cx1, st1 * c + ct1 * s, ct1 * c - st1 * s


@numba.njit(cache=True)
def rhs_pair(tau, y1a, y2a, y3a, y4a, y1b, y2b, y3b, y4b, ca, cb, k):
    """The pair's derivatives: (y1', y2', y3', y4', z') of bubble a, then of bubble b; scalars in, a 10-tuple out.

    Args:
        tau: time in acoustic cycles of f0.
        y1a, y2a, y3a, y4a: bubble a's R/R0a, its tau-derivative, x/lambda0, its tau-derivative.
        y1b, y2b, y3b, y4b: bubble b's.
        ca, cb: each bubble's coefficient vector (:func:`pair_coefficients`).
        k: the coupling's and the f1 wave's phase (NCOUPLING float64).

    Returns:
        the ten derivatives (no allocation).
    """
    trig_a, trig_b = phased(field_trig(tau, y3a, ca), k), phased(field_trig(tau, y3b, cb), k)
    na, da = radial_terms(y1a, y2a, y4a, ca, trig_a)
    nb, db = radial_terms(y1b, y2b, y4b, cb, trig_b)
    gap = y3b - y3a
    e = 1.0 if gap >= 0.0 else -1.0
    inv_d = 1.0 / abs(gap)
    # [da, a12; a21, db] [y2a'; y2b'] = [ra; rb]
    a12, a21 = k[K_AB] * y1b * y1b * inv_d, k[K_BA] * y1a * y1a * inv_d
    ra = na - 2.0 * k[K_AB] * y1b * y2b * y2b * inv_d
    rb = nb - 2.0 * k[K_BA] * y1a * y2a * y2a * inv_d
    det = da * db - a12 * a21
    dy2a, dy2b = (ra * db - a12 * rb) / det, (da * rb - a21 * ra) / det
    inv_d2 = inv_d * inv_d
    dy4a = (translational_acceleration(y1a, y2a, y4a, ca, trig_a)
            - e * k[T_B] * (2.0 * y1b * y2b * y2b + y1b * y1b * dy2b) * inv_d2)
    dy4b = (translational_acceleration(y1b, y2b, y4b, cb, trig_b)
            + e * k[T_A] * (2.0 * y1a * y2a * y2a + y1a * y1a * dy2a) * inv_d2)
    return y2a, dy2a, y4a, dy4a, y3a, y2b, dy2b, y4b, dy4b, y3b


@numba.njit(cache=True)
def rhs_pair_vector(tau, y, ca, cb, k):
    """:func:`rhs_pair` on a state array of ten (the SciPy path)."""
    d = rhs_pair(tau, y[0], y[1], y[2], y[3], y[5], y[6], y[7], y[8], ca, cb, k)
    out = np.empty(10)
    for i in range(10):
        out[i] = d[i]
    return out


@numba.njit(cache=True)
def touching(y, k) -> bool:
    """Whether the bubbles touch: their centres' distance at most the sum of their radii (both in lambda0).

    Args:
        y: the pair's state (ten values).
        k: the coupling's coefficients (the radii R0 / lambda0).

    Returns:
        True when D <= R_a + R_b.
    """
    return abs(y[7] - y[2]) <= y[0] * k[R0A_L] + y[5] * k[R0B_L]
