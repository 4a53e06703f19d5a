"""Two coupled bubbles (bubblerep.physics.two_bubbles), in regimes where the motion is regular: the uncoupled pair is
two single bubbles, the pair is symmetric under exchange and mirroring, bubbles in phase attract and in antiphase
repel, and touching bubbles are seen."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from bubblerep.params import System
from bubblerep.physics.model import coefficients, rhs_vector
from bubblerep.physics.two_bubbles import pair_coefficients, rhs_pair_vector, touching

SYSTEM = System()
TOL = dict(method="DOP853", rtol=1e-12, atol=1e-12)


def _rest(x):
    return [1.0, 0.0, x, 0.0, 0.0]


def _pair(x_a, x_b, r_a, r_b, pa0, pa1, cycles, coupled=True):
    ca, cb, k = pair_coefficients(SYSTEM, pa0, pa1, r_a, r_b, coupled)
    sol = solve_ivp(rhs_pair_vector, (0.0, cycles), _rest(x_a) + _rest(x_b), args=(ca, cb, k), **TOL)
    assert sol.success
    return sol.y[:, -1]


def _single(x, r, pa0, pa1, cycles):
    sol = solve_ivp(rhs_vector, (0.0, cycles), _rest(x), args=(coefficients(SYSTEM, pa0, pa1, radius_um=r),), **TOL)
    return sol.y[:, -1]


def test_the_uncoupled_pair_is_two_single_bubbles():
    end = _pair(0.1, 0.2, 60.0, 50.0, 0.2, 0.1, 50, coupled=False)
    np.testing.assert_allclose(end[2], _single(0.1, 60.0, 0.2, 0.1, 50)[2], atol=1e-9)
    np.testing.assert_allclose(end[7], _single(0.2, 50.0, 0.2, 0.1, 50)[2], atol=1e-9)
    np.testing.assert_allclose(end[[0, 5]], [_single(0.1, 60.0, 0.2, 0.1, 50)[0], _single(0.2, 50.0, 0.2, 0.1, 50)[0]],
                               atol=1e-9)


def test_exchanging_the_bubbles_exchanges_their_trajectories():
    ab = _pair(0.1, 0.16, 60.0, 50.0, 0.3, 0.2, 20)
    ba = _pair(0.16, 0.1, 50.0, 60.0, 0.3, 0.2, 20)
    np.testing.assert_allclose(ab[:5], ba[5:], atol=1e-12)
    np.testing.assert_allclose(ab[5:], ba[:5], atol=1e-12)


@pytest.mark.parametrize("centre, pa0, pa1", [(0.25, 0.3, 0.0), (0.125, 0.0, 0.3)])
def test_equal_bubbles_placed_mirror_symmetrically_stay_so(centre, pa0, pa1):
    d = 0.03
    end = _pair(centre - d, centre + d, 60.0, 60.0, pa0, pa1, 20)
    assert end[2] - centre == pytest.approx(-(end[7] - centre), abs=1e-12)
    assert end[0] == pytest.approx(end[5], abs=1e-12)


def test_equal_bubbles_in_phase_attract():
    """At weak driving the two radii oscillate in phase, so the secondary force pulls them together: the
    separation with the coupling falls below the separation without it."""
    coupled = _pair(0.13, 0.17, 60.0, 60.0, 0.1, 0.0, 20)
    free = _pair(0.13, 0.17, 60.0, 60.0, 0.1, 0.0, 20, coupled=False)
    assert (coupled[7] - coupled[2]) < (free[7] - free[2]) - 1e-10


@pytest.mark.parametrize("r_b, sign", [(62.0, -1), (80.0, +1)])
def test_bubbles_on_either_side_of_the_50_khz_resonance_repel(r_b, sign):
    """Driven at 50 kHz alone, a 60 um bubble and one of 62 um (both below the 66 um resonance: in phase) attract;
    one of 80 um (above it: antiphase) repels."""
    coupled = _pair(0.10, 0.14, 60.0, r_b, 0.0, 0.05, 20)
    free = _pair(0.10, 0.14, 60.0, r_b, 0.0, 0.05, 20, coupled=False)
    assert sign * ((coupled[7] - coupled[2]) - (free[7] - free[2])) > 1e-6


def test_touching_bubbles_are_seen():
    _, _, k = pair_coefficients(SYSTEM, 0.1, 0.0, 60.0, 50.0)
    sum_of_radii = k[4] + k[5]  # R0a + R0b in lambda0
    y = np.array(_rest(0.1) + _rest(0.1 + 0.99 * sum_of_radii))
    assert touching(y, k)
    y[7] = 0.1 + 1.01 * sum_of_radii
    assert not touching(y, k)


def test_the_compiled_pair_is_the_independent_si_path():
    """The same equations written again in SI units with a NumPy solve of the four accelerations
    (bubblerep.solvers.reference_pair): 50 cycles at 1e-12, a 60 and an 80 um bubble 0.04 lambda0 apart under both
    components, within 1e-9 (positions in lambda0, radii in R0)."""
    from bubblerep.solvers.reference_pair import solve_pair_reference

    compiled = _pair(0.10, 0.14, 60.0, 80.0, 0.1, 0.05, 50)
    reference = solve_pair_reference(SYSTEM, 0.1, 0.05, (60.0, 80.0), (0.10, 0.14), 50)
    np.testing.assert_allclose(compiled[[0, 2, 5, 7]], reference[[0, 2, 4, 6]], atol=1e-9)
    uncoupled = _pair(0.10, 0.14, 60.0, 80.0, 0.1, 0.05, 50, coupled=False)
    assert np.abs(compiled[[2, 7]] - uncoupled[[2, 7]]).max() > 1e-7  # the coupling is felt at this distance


def _coupling_drift(radii, x_a, x_b, pa0, pa1):
    """The coupling's drift of the distance, lambda0 per cycle: (D coupled - D uncoupled) from cycle 150 to 450
    (cycle means, after the transient), for pairs at rest (arrays of starts), by the pair's compiled integrator."""
    from bubblerep.params import Solver
    from bubblerep.solvers.pair import solve_pair_batch

    solver = Solver.from_dict({"method": "dop853", "rtol": 1e-10, "atol": 1e-12})
    y0 = np.zeros((np.size(x_a), 8))
    y0[:, 0] = y0[:, 4] = 1.0
    y0[:, 2], y0[:, 6] = x_a, x_b
    gaps = [solve_pair_batch(SYSTEM, solver, pa0, pa1, y0, 450, 301, radii_um=radii, coupled=coupled).x_mean
            for coupled in (True, False)]
    excess = (gaps[0][:, :, 1] - gaps[0][:, :, 0]) - (gaps[1][:, :, 1] - gaps[1][:, :, 0])
    return (excess[:, -1] - excess[:, 0]) / 300.0


@pytest.mark.parametrize("radii, x, amplitudes", [
    ((60.0, 60.0), (0.238, 0.262), (0.02, 0.0)),    # equal bubbles about the 25 kHz antinode: in phase, attraction
    ((60.0, 80.0), (0.113, 0.137), (0.0, 0.01)),    # either side of the 66 um resonance at 50 kHz: repulsion
])
def test_the_secondary_bjerknes_drift_is_linear_theorys(radii, x, amplitudes):
    """At small driving and k1 D = 0.30, the distance's drift with the coupling on minus off (cycles 150-450, after
    the transient) against -rho <V_a' V_b'> / (4 pi D^2) from each bubble's linear response and the drag balance:
    the same sign, within 10 %."""
    from bubblerep.physics.linear import relative_drift_lambda_per_cycle

    predicted = relative_drift_lambda_per_cycle(SYSTEM, radii, x, *amplitudes)
    measured = _coupling_drift(radii, x[0], x[1], *amplitudes)[0]
    assert measured == pytest.approx(predicted, rel=0.10)


def test_the_secondary_drift_falls_as_the_inverse_square_of_the_distance():
    """Equal bubbles about the 25 kHz antinode at D = 0.012 and 0.024 lambda0 (k1 D <= 0.3): the coupling's drift of
    their distance (on minus off, cycles 150-450) falls by 2^2 when D doubles."""
    d = np.array([0.012, 0.024])
    drifts = _coupling_drift((60.0, 60.0), 0.25 - d / 2, 0.25 + d / 2, 0.02, 0.0)
    assert np.log2(drifts[1] / drifts[0]) == pytest.approx(-2.0, abs=0.15)


def test_each_radius_deviation_from_the_uncoupled_motion_falls_as_the_inverse_distance():
    """Equal 60 um bubbles about the 25 kHz antinode at 0.02 bar, D = 0.012 and 0.024 lambda0 (k1 D <= 0.3): the
    part of R(t) at the drive's frequency that the coupling adds (coupled minus uncoupled, cycles 40-60, after the
    start's ringing has decayed) halves when D doubles, as the radiated pressure's 1/D. (The per-cycle range of R
    carries the natural frequency's harmonics as well and falls as D^-1.3 here; docs/model.md.)"""
    times = np.linspace(40.0, 60.0, 20 * 64 + 1)

    def radius(d, coupled):
        ca, cb, k = pair_coefficients(SYSTEM, 0.02, 0.0, 60.0, 60.0, coupled)
        sol = solve_ivp(rhs_pair_vector, (0.0, 60.0), _rest(0.25 - d / 2) + _rest(0.25 + d / 2), args=(ca, cb, k),
                        t_eval=times, **TOL)
        return sol.y[[0, 5]]

    added = [np.abs(np.mean((radius(d, True) - radius(d, False)) * np.exp(-2j * np.pi * times), axis=1))
             for d in (0.012, 0.024)]
    slopes = np.log2(added[1] / added[0])
    np.testing.assert_allclose(slopes, -1.0, atol=0.1)
