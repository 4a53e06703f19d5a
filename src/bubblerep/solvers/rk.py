"""Pieces shared by the explicit Runge-Kutta steps: 5-tuple arithmetic, the RHS, the error test.

The state is a 5-tuple (the model's four components and the running integral of
x/lambda0), held in registers on the GPU: no arrays, so one source compiles for
the CPU and for CUDA device code.
"""

from __future__ import annotations

import math

import numba

from ..physics.model import rhs


@numba.njit(cache=True, inline="always")
def axpy(y, k, s):
    """y + s k for 5-tuples.

    Args:
        y, k: 5-tuples.
        s: the scalar factor.

    Returns:
        the 5-tuple y + s k.
    """
    return (y[0] + s * k[0], y[1] + s * k[1], y[2] + s * k[2], y[3] + s * k[3], y[4] + s * k[4])


@numba.njit(cache=True, inline="always")
def rhs5(tau, y, c):
    """The model's derivatives at the 5-tuple ``y`` (:func:`~bubblerep.physics.model.rhs`).

    Args:
        tau: the time, cycles.
        y: (R/R0, d(R/R0)/dτ, x/λ0, d(x/λ0)/dτ, ∫x/λ0 dτ); the last is not read.
        c: the coefficient vector.

    Returns:
        the 5-tuple dy/dτ (the last component is x/λ0).
    """
    return rhs(tau, y[0], y[1], y[2], y[3], c)


@numba.njit(cache=True, inline="always")
def tolerance(y_i, y_new_i, atol, rtol):
    """The MPGOS per-component tolerance tol_i = max(rtol max(|y_new,i|, |y_i|), atol).

    Args:
        y_i, y_new_i: the component before and after the trial step.
        atol, rtol: the absolute and relative tolerances.

    Returns:
        tol_i.
    """
    return max(rtol * max(abs(y_new_i), abs(y_i)), atol)


@numba.njit(cache=True, inline="always")
def tolerance_ratio(y, y_new, err, atol, rtol):
    """MPGOS-style per-component test: min_i tol_i / |err_i| (:func:`tolerance`); > 1 accepts the step.

    Args:
        y, y_new: the 5-tuples before and after the trial step.
        err: the step's error estimate, a 5-tuple.
        atol, rtol: the tolerances.

    Returns:
        the ratio; NaN when the trial state or its error is not finite, or R <= 0.
    """
    ratio = math.inf
    for i in range(5):
        if not math.isfinite(y_new[i]) or not math.isfinite(err[i]):
            return math.nan
        tol = tolerance(y[i], y_new[i], atol, rtol)
        e = abs(err[i])
        if e * ratio > tol:  # e > 0 here, so ratio = tol / e without a division by zero
            ratio = tol / e
    if y_new[0] <= 0.0:
        return math.nan
    return ratio
