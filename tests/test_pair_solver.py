"""The pair's integrator (bubblerep.solvers.pair) against independent paths, where the motion is regular: SciPy's
integration of the same equations, two single bubbles when the coupling is off, the exchange of the bubbles;
and touching bubbles end with their own status, never a NaN."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from bubblerep.params import ParameterError, Solver, System
from bubblerep.physics.two_bubbles import pair_coefficients, rhs_pair_vector
from bubblerep.solvers.batch import solve_batch
from bubblerep.solvers.pair import solve_pair_batch
from bubblerep.solvers.reference_pair import solve_pair_reference
from bubblerep.solvers.status import Status

SYSTEM = System()
SOLVER = Solver()
TIGHT = Solver.from_dict({**SOLVER.to_dict(), "atol": 1e-12, "rtol": 1e-12})


def _rest(x_a, x_b):
    return [[1.0, 0.0, x_a, 0.0, 1.0, 0.0, x_b, 0.0]]


def test_the_pair_integrates_its_equations_as_scipy_does():
    """At 1e-12 both ways, 50 cycles of moderate driving with the coupling on: the positions to 1e-9 lambda0 against
    SciPy's DOP853 on the same right-hand side (which tests/test_two_bubbles.py holds to the SI path)."""
    pair = solve_pair_batch(SYSTEM, TIGHT, 0.3, 0.2, _rest(0.1, 0.16), 50, radii_um=(60.0, 50.0))
    ca, cb, k = pair_coefficients(SYSTEM, 0.3, 0.2, 60.0, 50.0)
    start = [1.0, 0.0, 0.1, 0.0, 0.0, 1.0, 0.0, 0.16, 0.0, 0.0]
    sol = solve_ivp(rhs_pair_vector, (0.0, 50.0), start, args=(ca, cb, k), method="DOP853", rtol=1e-12, atol=1e-12)
    reference = sol.y[[0, 1, 2, 3, 5, 6, 7, 8], -1]
    assert pair.status[0] == Status.OK and sol.success
    np.testing.assert_allclose(pair.state[0, [2, 6]], reference[[2, 6]], rtol=0, atol=1e-9)
    np.testing.assert_allclose(pair.state[0, [0, 4]], reference[[0, 4]], rtol=0, atol=1e-7)


def test_the_uncoupled_pair_follows_two_single_bubbles():
    """Coupling off: each bubble's end position and radius and its per-cycle mean positions as the single-bubble
    solver's, to 1e-9 (one step sequence for the pair, so not bit for bit; the radius extrema over the step points
    sample differently and are not compared)."""
    pair = solve_pair_batch(SYSTEM, SOLVER, 0.3, 0.2, _rest(0.1, 0.16), 50, radii_um=(60.0, 50.0), coupled=False)
    for m, (x0, radius) in enumerate(((0.1, 60.0), (0.16, 50.0))):
        single = solve_batch(SYSTEM, SOLVER, 0.3, 0.2, [[1.0, 0.0, x0, 0.0]], 50, radius_um=radius)
        np.testing.assert_allclose(pair.state[0, 4 * m + 2], single.state[0, 2], rtol=0, atol=1e-9)
        np.testing.assert_allclose(pair.x_mean[0, :, m], single.x_mean[0], rtol=0, atol=1e-9)
        np.testing.assert_allclose(pair.state[0, 4 * m], single.state[0, 0], rtol=0, atol=1e-9)


def test_exchanging_the_bubbles_exchanges_their_trajectories():
    ab = solve_pair_batch(SYSTEM, SOLVER, 0.3, 0.2, _rest(0.1, 0.16), 30, radii_um=(60.0, 50.0))
    ba = solve_pair_batch(SYSTEM, SOLVER, 0.3, 0.2, _rest(0.16, 0.1), 30, radii_um=(50.0, 60.0))
    np.testing.assert_allclose(ab.state[0, :4], ba.state[0, 4:], rtol=0, atol=1e-12)
    np.testing.assert_allclose(ab.x_mean[0, :, ::-1], ba.x_mean[0], rtol=0, atol=1e-12)


def test_both_methods_and_rows_in_parallel_agree():
    """RKCK45 and DOP853 on the same pairs (one per row, distinct separations) to 1e-8 lambda0; two threads give
    each row the result it gets alone."""
    y0 = np.repeat(_rest(0.1, 0.16), 4, axis=0)
    y0[:, 6] += np.linspace(0.0, 0.01, 4)
    rkck = Solver.from_dict({**TIGHT.to_dict(), "method": "rkck45"})
    both = [solve_pair_batch(SYSTEM, s, 0.2, 0.1, y0, 20, radii_um=(60.0, 50.0), threads=2) for s in (TIGHT, rkck)]
    np.testing.assert_allclose(both[0].state[:, [2, 6]], both[1].state[:, [2, 6]], rtol=0, atol=1e-8)
    alone = solve_pair_batch(SYSTEM, TIGHT, 0.2, 0.1, y0[2:3], 20, radii_um=(60.0, 50.0), threads=1)
    assert np.array_equal(alone.state[0], both[0].state[2])


@pytest.mark.parametrize("gap", [0.004, 0.01])
def test_attracting_bubbles_touch_and_stop_with_their_own_status(gap):
    """Two equal bubbles a few radii apart attract (in phase) until they touch: the integration stops there, with a
    finite state whose separation is the sum of the radii to a step's travel."""
    result = solve_pair_batch(SYSTEM, SOLVER, 0.3, 0.0, _rest(0.15, 0.15 + gap), 200, radii_um=(60.0, 60.0))
    assert result.status[0] == Status.TOUCHING
    assert 0.0 < result.tau[0] < 200 and np.isfinite(result.state).all()
    radii_over_lambda = 60e-6 / (SYSTEM.liquid.sound_speed_m_s / (SYSTEM.drive.f0_khz * 1e3))
    separation = result.state[0, 6] - result.state[0, 2]
    reach = radii_over_lambda * (result.state[0, 0] + result.state[0, 4])
    assert separation <= reach and separation > 0.9 * reach


def test_bubbles_that_start_touching_are_not_integrated():
    result = solve_pair_batch(SYSTEM, SOLVER, 0.3, 0.0, _rest(0.15, 0.1501), 10, radii_um=(60.0, 60.0))
    assert result.status[0] == Status.TOUCHING and result.accepted_steps[0] == 0


@pytest.mark.parametrize("kwargs, message", [
    (dict(y0=np.zeros((1, 4))), "expected \\(n, 8\\)"),
    (dict(radii_um=(60.0, 50.0, 40.0)), "radii_um"),
    (dict(pa0_bar=-0.1), "pa0_bar"),
])
def test_bad_input_is_refused_clearly(kwargs, message):
    args = dict(pa0_bar=0.1, pa1_bar=0.0, y0=_rest(0.1, 0.2), radii_um=(60.0, 50.0)) | kwargs
    with pytest.raises(ParameterError, match=message):
        solve_pair_batch(SYSTEM, SOLVER, args["pa0_bar"], args["pa1_bar"], args["y0"], 5, radii_um=args["radii_um"])


def test_the_50_khz_phase_is_the_si_paths_and_zero_is_no_phase():
    """The f1 wave's phase (the two-bubble task's third control): against the SI path with the same phase to 1e-9
    lambda0 over 20 cycles at 1e-12; phase 0 gives the phaseless result bit for bit; a phase moves the bubbles."""
    phased = solve_pair_batch(SYSTEM, TIGHT, 0.2, 0.3, _rest(0.1, 0.14), 20, radii_um=(60.0, 80.0), phase1_rad=1.1)
    reference = solve_pair_reference(SYSTEM, 0.2, 0.3, (60.0, 80.0), (0.1, 0.14), 20, phase1_rad=1.1)
    np.testing.assert_allclose(phased.state[0, [2, 6]], reference[[2, 6]], rtol=0, atol=1e-9)
    plain = solve_pair_batch(SYSTEM, SOLVER, 0.2, 0.3, _rest(0.1, 0.14), 20, radii_um=(60.0, 80.0))
    zero = solve_pair_batch(SYSTEM, SOLVER, 0.2, 0.3, _rest(0.1, 0.14), 20, radii_um=(60.0, 80.0), phase1_rad=0.0)
    shifted = solve_pair_batch(SYSTEM, SOLVER, 0.2, 0.3, _rest(0.1, 0.14), 20, radii_um=(60.0, 80.0), phase1_rad=1.1)
    assert np.array_equal(plain.state, zero.state)
    assert np.abs(shifted.state[0, [2, 6]] - plain.state[0, [2, 6]]).max() > 1e-6
