"""An exported policy file: bad files and bad observations are refused in one line, in Python and the CLI."""

import numpy as np
import pytest
import torch

from bubblerep.agents.policy import PolicyFileError, load_policy
from bubblerep.cli import main

SHIPPED = "models/case_study_policy.pt"


@pytest.fixture(params=["text", "foreign_dict", "tensor"])
def not_a_policy(request, tmp_path):
    path = tmp_path / f"{request.param}.pt"
    if request.param == "text":
        path.write_text("these are not weights\n")
    else:
        torch.save({"weights": [1, 2]} if request.param == "foreign_dict" else torch.zeros(3), path)
    return path


def test_load_policy_names_the_file_that_is_not_a_policy(not_a_policy):
    with pytest.raises(ValueError, match=f"{not_a_policy} is not a bubblerep policy") as info:
        load_policy(not_a_policy)
    assert isinstance(info.value, PolicyFileError) and "\n" not in str(info.value)


def test_policy_act_on_a_foreign_file_is_one_line_and_exit_2(not_a_policy, capsys):
    assert main(["policy", "act", "--policy", str(not_a_policy), "--obs", "0.8", "0.4", "0.4"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and str(not_a_policy) in err and "not a bubblerep policy" in err


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_a_non_finite_observation_is_refused(bad, capsys):
    policy = load_policy(SHIPPED)
    obs = np.array([[0.8, 0.4, 0.4], [0.8, bad, 0.4]], np.float32)
    with pytest.raises(ValueError, match="not finite"):
        policy(obs)
    assert policy(obs[:1]).shape == (1, 2)  # the finite row alone is fine
    if bad < 0:
        return  # argparse reads "-inf" as an option, not a value
    assert main(["policy", "act", "--policy", SHIPPED, "--obs", str(bad), "0.4", "0.4"]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and "not finite" in captured.err and captured.err.count("\n") == 1
