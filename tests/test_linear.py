"""Linear theory: resonance radii, the undamped limit, equilibria, and the weak-field drift of the model."""

import math

import numpy as np
import pytest

from bubblerep.params import InitialState, System
from bubblerep.physics import linear
from bubblerep.physics.linear import drift_lambda_per_cycle, travel_cycles
from bubblerep.solvers.batch import solve_trajectory


def test_resonance_radii_are_the_papers():
    assert linear.resonance_radius(25e3) * 1e6 == pytest.approx(131.0, abs=0.5)
    assert linear.resonance_radius(50e3) * 1e6 == pytest.approx(66.0, abs=0.5)
    # the 60 um bubble resonates at about 55 kHz, just above f1 (docs/model.md)
    assert linear.natural_frequency_hz(System()) == pytest.approx(55e3, rel=0.01)
    with pytest.raises(ValueError):
        linear.resonance_radius(0.0)


def test_bjerknes_force_undamped_limit():
    """Without viscous and radiation damping the force is pi R0 PA^2 k sin(2kx) / (rho (w_n^2 - w^2))."""
    c = 1.5e7  # radiation damping ~ w R0 / c -> 0 (the wavelength grows with c; x is in lambda0)
    system = System.from_dict({"liquid": {"viscosity_pa_s": 1e-12, "sound_speed_m_s": c}})
    x = np.linspace(0.01, 0.49, 7)
    force = linear.bjerknes_force_n(system, x, 0.3, 0.2)
    r0, rho = 60e-6, 998.0
    wn = 2 * math.pi * linear.natural_frequency_hz(system)
    for i, (f_hz, pa) in enumerate(((25e3, 0.3e5), (50e3, 0.2e5))):
        w, k = 2 * math.pi * f_hz, 2 * math.pi * f_hz / c
        expected = math.pi * r0 * pa**2 * k * np.sin(2 * k * x * system.wavelength_m) / (rho * (wn**2 - w**2))
        # (at x = 0.25 both are round-off zeros)
        np.testing.assert_allclose(force[i], expected, rtol=1e-6, atol=1e-9 * np.abs(expected).max())


def test_equilibria_single_component():
    system = System()
    stable, unstable = linear.linear_equilibria(system, 0.2, 0.0)
    np.testing.assert_allclose(stable, [0.25], atol=1e-9)  # below resonance: to the antinode
    np.testing.assert_allclose(unstable, [0.0, 0.5], atol=1e-9)
    stable, _ = linear.linear_equilibria(system, 0.0, 0.05)
    np.testing.assert_allclose(stable, [0.125, 0.375], atol=1e-9)
    # both: an intermediate equilibrium between the antinodes 0.125 and 0.25 (paper, Fig. 2 at low PA0)
    stable, _ = linear.linear_equilibria(system, 0.3, 0.1)
    assert np.any((stable > 0.125) & (stable < 0.25))


def test_antinodes():
    f0, f1 = linear.antinodes_over_lambda(System(), 0.5)
    np.testing.assert_allclose(f0, [0.25])
    np.testing.assert_allclose(f1, [0.125, 0.375])


@pytest.mark.parametrize("x0", [0.05, 0.1, 0.15, 0.2])
def test_linear_drift_matches_the_model_in_a_weak_field(system, solver, x0):
    """PA0 = 0.2, PA1 = 0 bar: same sign and within 30% over 50 cycles."""
    traj = solve_trajectory(system, solver, InitialState(x_over_lambda=x0), 50, 0.2, 0.0)
    model = traj.x_final - x0
    theory = float(linear.drift_lambda_per_cycle(system, x0, 0.2, 0.0)) * 50
    assert np.sign(model) == np.sign(theory) != 0
    assert model / theory == pytest.approx(1.0, abs=0.3)


def test_travel_time_of_a_sinusoidal_drift_is_the_analytic_one():
    """dx/dt = A sin(4 pi x): t = ln(tan(2 pi x1) / tan(2 pi x0)) / (4 pi A)."""
    a = 2.0e-4  # lambda0 per cycle

    def drift(x):
        return a * np.sin(4.0 * np.pi * x)

    for x0, x1 in ((0.05, 0.24), (0.1, 0.2), (0.2, 0.06)):
        exact = np.log(np.tan(2 * np.pi * x1) / np.tan(2 * np.pi * x0)) / (4 * np.pi * a)
        if x1 < x0:
            assert travel_cycles(drift, x0, x1) == math.inf  # the drift points up: it never goes down
        else:
            assert travel_cycles(drift, x0, x1) == pytest.approx(exact, rel=1e-9)
    assert travel_cycles(drift, 0.2, 0.3) == math.inf  # the antinode at 0.25 stops it
    assert travel_cycles(drift, 0.1, 0.1) == 0.0


def test_travel_time_under_the_f0_drift_scales_as_one_over_the_amplitude_squared(system):
    def cycles(pa0_bar):
        return travel_cycles(lambda x: drift_lambda_per_cycle(system, x, pa0_bar, 0.0), 0.05, 0.24)

    # the f0 drift alone is A sin(4 pi x): the analytic time, with A read off at x = 1/8
    a = float(drift_lambda_per_cycle(system, 0.125, 0.2, 0.0))
    exact = np.log(np.tan(2 * np.pi * 0.24) / np.tan(2 * np.pi * 0.05)) / (4 * np.pi * a)
    assert cycles(0.2) == pytest.approx(exact, rel=1e-9)
    assert cycles(0.1) == pytest.approx(4.0 * cycles(0.2), rel=1e-9)
