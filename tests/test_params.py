"""Parameter sections: defaults, validation messages naming key and range, dict round trip."""

import numpy as np
import pytest

from bubblerep.params import Bubble, Drive, InitialState, Liquid, ModelSwitches, ParameterError, Solver, System
from bubblerep.physics.model import NCOEF, coefficients


def test_defaults_are_the_paper_values():
    system = System()
    assert system.bubble.equilibrium_radius_um == 60.0
    assert (system.drive.f0_khz, system.drive.f1_khz) == (25.0, 50.0)
    assert system.wavelength_m == pytest.approx(0.06)
    assert Solver().atol == Solver().rtol == 1e-10


@pytest.mark.parametrize("cls, key, value, allowed", [
    (Bubble, "equilibrium_radius_um", 0.0, "> 0.0 um"),
    (Bubble, "equilibrium_radius_um", -5.0, "> 0.0 um"),
    (Drive, "f0_khz", 0.0, "> 0.0 kHz"),
    (Drive, "f1_khz", -50.0, "> 0.0 kHz"),
    (InitialState, "x_over_lambda", -0.01, "in [0.0, 0.5] lambda0"),
    (InitialState, "x_over_lambda", 0.51, "in [0.0, 0.5] lambda0"),
    (Solver, "atol", 0.0, "in (0.0, 1.0]"),
    (Solver, "rtol", -1e-10, "in (0.0, 1.0]"),
    (Liquid, "density_kg_m3", float("nan"), "> 0.0 kg/m^3"),
])
def test_bad_value_names_key_and_range(cls, key, value, allowed):
    with pytest.raises(ParameterError) as err:
        cls.from_dict({key: value})
    message = str(err.value)
    assert f"{cls.SECTION}.{key}" in message
    assert allowed in message


def test_unknown_key_and_wrong_type_are_errors():
    with pytest.raises(ParameterError, match="drive.pa2_bar"):
        Drive.from_dict({"pa2_bar": 0.1})
    with pytest.raises(ParameterError, match="model.liquid_velocity_in_drag"):
        ModelSwitches.from_dict({"liquid_velocity_in_drag": "yes"})
    with pytest.raises(ParameterError, match="solver.max_steps"):
        Solver.from_dict({"max_steps": 10.5})
    with pytest.raises(ParameterError, match="liquid.vapour_pressure_bar"):
        Liquid.from_dict({"vapour_pressure_bar": 1.5})
    with pytest.raises(ParameterError, match="h_min_cycles <= h_init_cycles"):
        Solver.from_dict({"h_init_cycles": 1e-15})


def test_system_round_trip_and_coefficients():
    system = System.from_dict({"drive": {"f1_khz": 75.0}, "model": {"convective_pressure_derivative": True}})
    assert System.from_dict(system.to_dict()) == system
    assert coefficients(system, 0.2, 0.1).shape == (NCOEF,)
    assert coefficients(system, [0.1, 0.2], [0.0, 0.3]).shape == (2, NCOEF)
    with pytest.raises(ParameterError, match="pa1_bar = -0.5"):
        coefficients(system, [0.1, 0.2], [0.0, -0.5])


def test_initial_state_in_dimensionless_units():
    system = System()
    y = InitialState(x_over_lambda=0.2, radius_over_r0=1.1, radius_velocity_m_s=1.5,
                     x_velocity_m_s=3.0).dimensionless(system)
    np.testing.assert_allclose(y, [1.1, 1.5 / (60e-6 * 25e3), 0.2, 3.0 / 1500.0])
