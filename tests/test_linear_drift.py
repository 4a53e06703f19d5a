"""The drift check (rule linear_drift): the simulated drift against linear theory, each component alone."""

import numpy as np
import pytest

from bubblerep.experiments.physics.linear_drift import linear_drift_check
from bubblerep.experiments.physics.settings import LinearTheorySettings
from bubblerep.params import ParameterError


def _check(system, solver, **drift):
    keys = dict(drift_x0_over_lambda=(0.07, 0.2), drift_pa0_bar=(0.05, 0.3), drift_pa1_bar=(0.025,),
                drift_settle_cycles=50, drift_measure_cycles=50)  # the config's: the start-up settles in 50
    return linear_drift_check(system, solver, LinearTheorySettings(**{**keys, **drift}), threads=1)


def test_in_a_weak_field_the_simulated_drift_is_the_linear_one_and_the_gap_grows_with_the_amplitude(system, solver):
    ds = _check(system, solver)
    assert list(ds.component.values) == ["f0", "f0", "f1"]
    assert np.allclose(ds.pa.values, [0.05, 0.3, 0.025])
    assert (ds.status.values == 0).all() and ds.attrs["failed_runs"] == 0
    ratio = ds.simulated_over_linear.values
    weak = ratio[[0, 2]]
    assert np.all(np.abs(weak - 1) < 0.02)  # linear theory's own limit: small amplitudes
    assert np.all(np.abs(ratio[1] - 1) > np.abs(ratio[0] - 1))  # the second order grows with the amplitude
    # the ratio is of the two columns it is said to be, and the bubble drifted from its start to its mean position
    assert np.allclose(ratio, ds.simulated_drift.values / ds.linear_drift.values)
    assert np.all(np.sign(ds.mean_position.values - ds.x0.values) == np.sign(ds.simulated_drift.values))


def test_the_drift_check_keys_are_checked():
    with pytest.raises(ParameterError, match="drift_pa1_bar"):
        LinearTheorySettings(drift_pa1_bar=(0.0,))
    with pytest.raises(ParameterError, match="drift_x0_over_lambda"):
        LinearTheorySettings(drift_x0_over_lambda=(0.5,))
