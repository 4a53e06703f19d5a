"""The drift study of the two_bubbles stage: at k1 D = 0.3 and the weakest drivings the coupling's simulated drift of
the distance is linear theory's to 10 %, it falls with the separation faster than the primary forces' does, and
its figure renders."""

import numpy as np
import pytest

from bubblerep.envs import two_bubble_config_objects
from bubblerep.experiments.two_bubbles.drift import drift_study
from bubblerep.experiments.two_bubbles.settings import TwoBubbleStudy

STUDY = {"drift_separations_over_lambda": [0.024, 0.032], "drift_pa0_bar": [0.0, 0.02], "drift_pa1_bar": [0.01, 0.0]}


@pytest.fixture(scope="module")
def study():
    system, solver, _, task = two_bubble_config_objects({})
    return drift_study(system, solver, task, TwoBubbleStudy.from_config(STUDY, {}))


def test_the_simulated_drift_is_linear_theorys_at_weak_driving(study):
    ratio = study.secondary_simulated.sel(separation=0.024) / study.secondary_linear.sel(separation=0.024)
    np.testing.assert_allclose(ratio, 1.0, atol=0.10)
    assert (study.secondary_linear.isel(driving=0) > 0).all()  # either side of the 50 kHz resonance: apart
    assert (study.secondary_linear.isel(driving=1) < 0).all()  # both below the 25 kHz resonance: together


def test_the_coupling_fades_against_the_primary_force_with_the_separation(study):
    ratio = np.abs(study.secondary_linear / study.primary_linear)
    assert (ratio.isel(separation=1) < ratio.isel(separation=0)).all()


def test_the_figure_renders(study, tmp_path):
    from bubblerep.plots.style import save_figure
    from bubblerep.plots.two_bubble_drift import plot

    paths = save_figure(plot(study), tmp_path / "drift", dpi=50)
    assert all(p.stat().st_size > 1000 for p in paths)
