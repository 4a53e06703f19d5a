"""The Dormand-Prince 8(5,3) step (Hairer's DOP853): twelve stages, eighth order propagated.

Why this pair: at atol = rtol = 1e-10 an eighth-order method takes a few times
fewer steps than RKCK45 on this model; DOP853 is the best-studied eighth-order
embedded pair (Hairer, Norsett & Wanner, *Solving ODEs I*, 2nd ed., Sec. II.10),
the one SciPy and most ODE suites ship, so its step counts and accuracy can be
checked against an independent implementation. Its error estimate combines the
fifth- and third-order embedded solutions as Hairer's code does,
``|err5| * |e5| / sqrt(|e5|^2 + 0.01 |e3|^2)`` with ``|e|`` the norm of the
tolerance-scaled errors: O(h^8) for small steps, robust for large ones. The
blend factor is one number per step (a per-component blend jumps wherever a
component of err3 crosses zero, and the steps it rejects cost a quarter of the
work); the test on the result is the per-component one of :mod:`bubblerep.solvers.rk`. Verner's
pairs are comparable in cost but need more stages for the same order (13 for 8(7)).

The coefficients are Hairer's published tableau (dop853.f); a test checks the
order conditions. The step controller around this step is in :mod:`bubblerep.solvers.core`.
"""

from __future__ import annotations

import math

import numba

from .rk import axpy, rhs5, tolerance, tolerance_ratio

STAGES = 12
ORDER = 8  # the combined error estimate behaves as h^(ORDER+1): the controller uses 1/ORDER

# nodes c_2 .. c_12 (c_1 = 0)
C2 = 0.05260015195876773
C3 = 0.0789002279381516
C4 = 0.1183503419072274
C5 = 0.2816496580927726
C6 = 0.3333333333333333
C7 = 0.25
C8 = 0.3076923076923077
C9 = 0.6512820512820513
C10 = 0.6
C11 = 0.8571428571428571
C12 = 1.0
# coupling coefficients a_ij (the ones not listed are zero)
A2_1 = 0.05260015195876773
A3_1 = 0.0197250569845379
A3_2 = 0.0591751709536137
A4_1 = 0.02958758547680685
A4_3 = 0.08876275643042054
A5_1 = 0.2413651341592667
A5_3 = -0.8845494793282861
A5_4 = 0.924834003261792
A6_1 = 0.037037037037037035
A6_4 = 0.17082860872947386
A6_5 = 0.12546768756682242
A7_1 = 0.037109375
A7_4 = 0.17025221101954405
A7_5 = 0.06021653898045596
A7_6 = -0.017578125
A8_1 = 0.03709200011850479
A8_4 = 0.17038392571223998
A8_5 = 0.10726203044637328
A8_6 = -0.015319437748624402
A8_7 = 0.008273789163814023
A9_1 = 0.6241109587160757
A9_4 = -3.3608926294469414
A9_5 = -0.868219346841726
A9_6 = 27.59209969944671
A9_7 = 20.154067550477894
A9_8 = -43.48988418106996
A10_1 = 0.47766253643826434
A10_4 = -2.4881146199716677
A10_5 = -0.590290826836843
A10_6 = 21.230051448181193
A10_7 = 15.279233632882423
A10_8 = -33.28821096898486
A10_9 = -0.020331201708508627
A11_1 = -0.9371424300859873
A11_4 = 5.186372428844064
A11_5 = 1.0914373489967295
A11_6 = -8.149787010746927
A11_7 = -18.52006565999696
A11_8 = 22.739487099350505
A11_9 = 2.4936055526796523
A11_10 = -3.0467644718982196
A12_1 = 2.273310147516538
A12_4 = -10.53449546673725
A12_5 = -2.0008720582248625
A12_6 = -17.9589318631188
A12_7 = 27.94888452941996
A12_8 = -2.8589982771350235
A12_9 = -8.87285693353063
A12_10 = 12.360567175794303
A12_11 = 0.6433927460157636
# eighth-order weights b_j
B1 = 0.054293734116568765
B6 = 4.450312892752409
B7 = 1.8915178993145003
B8 = -5.801203960010585
B9 = 0.3111643669578199
B10 = -0.1521609496625161
B11 = 0.20136540080403034
B12 = 0.04471061572777259
# weights of the fifth-order and third-order error estimates
E5_1 = 0.01312004499419488
E5_6 = -1.2251564463762044
E5_7 = -0.4957589496572502
E5_8 = 1.6643771824549864
E5_9 = -0.35032884874997366
E5_10 = 0.3341791187130175
E5_11 = 0.08192320648511571
E5_12 = -0.022355307863886294
E3_1 = -0.18980075407240762
E3_6 = 4.450312892752409
E3_7 = 1.8915178993145003
E3_8 = -5.801203960010585
E3_9 = -0.4226823213237919
E3_10 = -0.1521609496625161
E3_11 = 0.20136540080403034
E3_12 = 0.02265179219836082


@numba.njit(cache=True, inline="always")
def _order_factor(y, y_new, err5, err3, atol, rtol):
    """Hairer's blend of the two estimates, ``|e5| / sqrt(|e5|^2 + 0.01 |e3|^2)`` over the components
    scaled by their tolerances (1 where both vanish): it turns the O(h^6) estimate into O(h^8)."""
    s5 = 0.0
    s3 = 0.0
    for i in range(5):
        tol = tolerance(y[i], y_new[i], atol, rtol)
        s5 += (err5[i] / tol) ** 2
        s3 += (err3[i] / tol) ** 2
    d = s5 + 0.01 * s3
    return math.sqrt(s5 / d) if d > 0.0 else 1.0


@numba.njit(cache=True)
def dop853_step(tau, y, k1, h, c, atol, rtol):
    """One DOP853 trial step from the 5-tuple ``y`` with ``k1 = f(tau, y)`` given.

    Stages k_i = f(tau + c_i h, y + h sum_j a_ij k_j) (each argument accumulated term by term), the
    eighth-order solution y_new = y + h sum_j b_j k_j, and Hairer's blended error estimate: with the
    fifth- and third-order estimates err5 = h sum_j e5_j k_j and err3 = h sum_j e3_j k_j and the norms
    over the tolerance-scaled components, ||e||^2 = sum_i (e_i / tol_i)^2 with
    tol_i = max(rtol max(|y_new,i|, |y_i|), atol),

        err = err5 * ||err5|| / sqrt(||err5||^2 + 0.01 ||err3||^2),

    one factor per step (a per-component blend jumps wherever a component of err3 crosses zero).

    This kernel stays whole (longer than the house's 80 lines): it is the innermost loop of every
    integration, compiled as one function for the CPU and the GPU, and splitting it would pass the
    twelve stages through calls the compilers do not always inline.

    Args:
        tau: the time, cycles.
        y: the 5-tuple state.
        k1: f(tau, y), kept from the previous accepted step.
        h: the trial step, cycles.
        c: the coefficient vector.
        atol, rtol: the tolerances.

    Returns:
        ``(y_new, ratio)``, ``ratio`` from :func:`~bubblerep.solvers.rk.tolerance_ratio` (> 1 accepts).
    """
    s = axpy(y, k1, h * A2_1)
    k2 = rhs5(tau + C2 * h, s, c)
    s = axpy(y, k1, h * A3_1)
    s = axpy(s, k2, h * A3_2)
    k3 = rhs5(tau + C3 * h, s, c)
    s = axpy(y, k1, h * A4_1)
    s = axpy(s, k3, h * A4_3)
    k4 = rhs5(tau + C4 * h, s, c)
    s = axpy(y, k1, h * A5_1)
    s = axpy(s, k3, h * A5_3)
    s = axpy(s, k4, h * A5_4)
    k5 = rhs5(tau + C5 * h, s, c)
    s = axpy(y, k1, h * A6_1)
    s = axpy(s, k4, h * A6_4)
    s = axpy(s, k5, h * A6_5)
    k6 = rhs5(tau + C6 * h, s, c)
    s = axpy(y, k1, h * A7_1)
    s = axpy(s, k4, h * A7_4)
    s = axpy(s, k5, h * A7_5)
    s = axpy(s, k6, h * A7_6)
    k7 = rhs5(tau + C7 * h, s, c)
    s = axpy(y, k1, h * A8_1)
    s = axpy(s, k4, h * A8_4)
    s = axpy(s, k5, h * A8_5)
    s = axpy(s, k6, h * A8_6)
    s = axpy(s, k7, h * A8_7)
    k8 = rhs5(tau + C8 * h, s, c)
    s = axpy(y, k1, h * A9_1)
    s = axpy(s, k4, h * A9_4)
    s = axpy(s, k5, h * A9_5)
    s = axpy(s, k6, h * A9_6)
    s = axpy(s, k7, h * A9_7)
    s = axpy(s, k8, h * A9_8)
    k9 = rhs5(tau + C9 * h, s, c)
    s = axpy(y, k1, h * A10_1)
    s = axpy(s, k4, h * A10_4)
    s = axpy(s, k5, h * A10_5)
    s = axpy(s, k6, h * A10_6)
    s = axpy(s, k7, h * A10_7)
    s = axpy(s, k8, h * A10_8)
    s = axpy(s, k9, h * A10_9)
    k10 = rhs5(tau + C10 * h, s, c)
    s = axpy(y, k1, h * A11_1)
    s = axpy(s, k4, h * A11_4)
    s = axpy(s, k5, h * A11_5)
    s = axpy(s, k6, h * A11_6)
    s = axpy(s, k7, h * A11_7)
    s = axpy(s, k8, h * A11_8)
    s = axpy(s, k9, h * A11_9)
    s = axpy(s, k10, h * A11_10)
    k11 = rhs5(tau + C11 * h, s, c)
    s = axpy(y, k1, h * A12_1)
    s = axpy(s, k4, h * A12_4)
    s = axpy(s, k5, h * A12_5)
    s = axpy(s, k6, h * A12_6)
    s = axpy(s, k7, h * A12_7)
    s = axpy(s, k8, h * A12_8)
    s = axpy(s, k9, h * A12_9)
    s = axpy(s, k10, h * A12_10)
    s = axpy(s, k11, h * A12_11)
    k12 = rhs5(tau + C12 * h, s, c)
    y_new = axpy(y, k1, h * B1)
    y_new = axpy(y_new, k6, h * B6)
    y_new = axpy(y_new, k7, h * B7)
    y_new = axpy(y_new, k8, h * B8)
    y_new = axpy(y_new, k9, h * B9)
    y_new = axpy(y_new, k10, h * B10)
    y_new = axpy(y_new, k11, h * B11)
    y_new = axpy(y_new, k12, h * B12)
    zero = (0.0, 0.0, 0.0, 0.0, 0.0)
    err5 = axpy(zero, k1, h * E5_1)
    err5 = axpy(err5, k6, h * E5_6)
    err5 = axpy(err5, k7, h * E5_7)
    err5 = axpy(err5, k8, h * E5_8)
    err5 = axpy(err5, k9, h * E5_9)
    err5 = axpy(err5, k10, h * E5_10)
    err5 = axpy(err5, k11, h * E5_11)
    err5 = axpy(err5, k12, h * E5_12)
    err3 = axpy(zero, k1, h * E3_1)
    err3 = axpy(err3, k6, h * E3_6)
    err3 = axpy(err3, k7, h * E3_7)
    err3 = axpy(err3, k8, h * E3_8)
    err3 = axpy(err3, k9, h * E3_9)
    err3 = axpy(err3, k10, h * E3_10)
    err3 = axpy(err3, k11, h * E3_11)
    err3 = axpy(err3, k12, h * E3_12)
    factor = _order_factor(y, y_new, err5, err3, atol, rtol)
    err = (factor * err5[0], factor * err5[1], factor * err5[2], factor * err5[3], factor * err5[4])
    return y_new, tolerance_ratio(y, y_new, err, atol, rtol)
