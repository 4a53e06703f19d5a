"""The ``bubblerep simulate`` command: JSON report, NetCDF output, clear errors."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from bubblerep.cli import main
from bubblerep.io import load_netcdf


def run_json(capsys, *argv):
    rc = main(["simulate", *argv, "--json"])
    return rc, json.loads(capsys.readouterr().out)


def test_simulate_json_report(capsys):
    rc, report = run_json(capsys, "--pa0", "0.2", "--pa1", "0", "--x0", "0.15", "--cycles", "50")
    assert rc == 0
    for key in ("x_final", "r_min", "r_max", "accepted_steps", "rejected_steps", "status", "wall_s"):
        assert key in report
    assert report["status"] == "OK" and report["solver"] == "rkck45"
    assert 0.14 < report["x_final"] < 0.16 and report["r_min"] < 1.0 < report["r_max"]
    assert report["accepted_steps"] > 50 * 50 and report["wall_s"] > 0


def test_simulate_lsoda_and_dop853_agree_with_rkck45(capsys):
    args = ("--pa0", "0.2", "--pa1", "0", "--x0", "0.05", "--cycles", "20")
    _, rk = run_json(capsys, *args)
    _, ref = run_json(capsys, *args, "--solver", "lsoda")
    _, dop = run_json(capsys, *args, "--solver", "dop853")
    assert ref["solver"] == "lsoda" and ref["rejected_steps"] is None
    assert dop["solver"] == "dop853" and dop["accepted_steps"] * 3 < rk["accepted_steps"]
    assert abs(rk["x_final"] - ref["x_final"]) < 1e-9 and abs(dop["x_final"] - rk["x_final"]) < 1e-9


def test_simulate_writes_netcdf_with_units_and_provenance(tmp_path, capsys):
    out = tmp_path / "sub" / "trajectory.nc"
    rc, report = run_json(capsys, "--pa0", "0.3", "--pa1", "0.1", "--x0", "0.1", "--cycles", "7",
                          "--out", str(out))
    assert rc == 0 and report["out"] == str(out)
    ds = load_netcdf(out)
    assert ds.sizes["cycle"] == 7
    for name in ("x_mean", "r_min", "r_max", "pa0_bar"):
        assert ds[name].attrs["units"] and ds[name].attrs["long_name"]
    for key in ("title", "source", "git_commit", "config", "config_hash", "seed", "created"):
        assert key in ds.attrs
    assert json.loads(ds.attrs["config"])["run"]["pa0_bar"] == 0.3
    assert float(ds.x_mean[-1]) == pytest.approx(report["x_final"], abs=1e-3)
    assert not list(out.parent.glob("*.tmp"))  # atomic: no temporary left behind
    assert np.isfinite(ds.x_mean).all()


def test_simulate_two_bubbles_reports_both_and_uncoupled_each_is_one_bubble(capsys, tmp_path):
    args = ("--pa0", "0.3", "--pa1", "0.1", "--x0", "0.10", "0.14", "--r0-um", "60", "80", "--cycles", "30")
    rc, pair = run_json(capsys, *args, "--out", str(tmp_path / "pair.nc"))
    _, free = run_json(capsys, *args, "--uncoupled")
    _, alone = run_json(capsys, "--pa0", "0.3", "--pa1", "0.1", "--x0", "0.14", "--r0-um", "80", "--cycles", "30")
    assert rc == 0 and pair["status"] == "OK" and pair["coupled"] and not free["coupled"]
    assert [b["r0_um"] for b in pair["bubbles"]] == [60.0, 80.0]
    assert abs(free["bubbles"][1]["x_final"] - alone["x_final"]) < 1e-9 and alone["r0_um"] == 80.0
    assert abs(pair["bubbles"][1]["x_final"] - free["bubbles"][1]["x_final"]) > 1e-6  # the coupling acts
    ds = load_netcdf(tmp_path / "pair.nc")
    assert ds.x_mean.dims == ("cycle", "bubble") and list(ds.r0_um.values) == [60.0, 80.0]
    assert float(ds.x_mean[-1, 1]) == pytest.approx(pair["bubbles"][1]["x_final"], abs=1e-3)


def test_simulate_two_bubbles_that_touch_exit_1_with_their_status(capsys):
    rc, report = run_json(capsys, "--pa0", "0.3", "--x0", "0.150", "0.154", "--cycles", "100")
    assert rc == 1 and report["status"] == "TOUCHING" and report["tau_final"] < 100


@pytest.mark.parametrize("argv, fragment", [
    (["--pa0", "0.1", "--x0", "0.1", "0.2", "0.3", "--cycles", "5"], "one or two positions"),
    (["--pa0", "0.1", "--x0", "0.1", "0.2", "--r0-um", "60", "--cycles", "5"], "as many radii"),
    (["--pa0", "0.1", "--x0", "0.1", "0.2", "--r0-um", "60", "-1", "--cycles", "5"], "equilibrium_radius_um"),
    (["--pa0", "0.1", "--x0", "0.1", "0.2", "--cycles", "5", "--solver", "lsoda"], "lsoda integrates one"),
])
def test_bad_two_bubble_arguments_give_one_line_error(capsys, argv, fragment):
    assert main(["simulate", *argv]) == 2
    err = capsys.readouterr().err
    assert fragment in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("argv, fragment", [
    (["--pa0", "-0.1", "--x0", "0.1", "--cycles", "5"], "pa0_bar = -0.1"),
    (["--pa0", "0.1", "--x0", "0.6", "--cycles", "5"], "initial.x_over_lambda"),
    (["--pa0", "0.1", "--x0", "0.1", "--cycles", "0"], "--cycles"),
    (["--pa0", "0.1", "--x0", "0.1", "--cycles", "5", "--atol", "0"], "solver.atol"),
    (["--pa0", "0.1", "--x0", "0.1", "--cycles", "5", "--config", "/no/such.yaml"], "config file not found"),
])
def test_bad_parameters_give_one_line_error(capsys, argv, fragment):
    assert main(["simulate", *argv]) == 2
    err = capsys.readouterr().err
    assert fragment in err and len(err.strip().splitlines()) == 1


def test_console_script_rejects_bad_arguments():
    exe = Path(sys.executable).with_name("bubblerep")  # installed beside the interpreter
    assert exe.is_file(), "the console script is installed with the package"
    proc = subprocess.run([exe, "simulate", "--pa0", "abc", "--x0", "0.1", "--cycles", "5"],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    assert "invalid float value" in proc.stderr and len(proc.stderr.strip().splitlines()) == 1
    proc = subprocess.run([exe, "simulate", "--help"], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0 and "--cycles" in proc.stdout and "example" in proc.stdout


def test_building_the_parser_imports_no_plotting_statistics_or_torch():
    """Every bubblerep command (each Snakemake job) builds the whole parser first: what a stage needs it imports
    itself, so a job pays only for its own libraries (scipy.stats and matplotlib cost ~3 s a start)."""
    code = ("import sys; from bubblerep.cli.app import build_parser; build_parser(); "
            "print(' '.join(m for m in ('torch', 'matplotlib', 'scipy.stats', 'xarray') if m in sys.modules))")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert proc.stdout.split() == []


def test_the_sweep_statistics_figures_are_named_alike_in_the_parser_and_the_plots():
    from bubblerep.cli import sweep_statistics as cli
    from bubblerep.plots import sweep_statistics as plots

    assert list(cli.FIGURES) == list(plots.FIGURES)


def test_bifurcation_stage_needs_its_amplitude(capsys):
    assert main(["bifurcation", "--out", "x.nc"]) == 2
    assert "--pa1" in capsys.readouterr().err
    assert main(["bifurcation", "--pa1", "-1", "--out", "x.nc"]) == 2
    assert "pa1_bar" in capsys.readouterr().err


def test_plot_reports_a_missing_input(tmp_path, capsys):
    assert main(["plot", "fig2", "--input", str(tmp_path / "none.nc"), "--out", str(tmp_path / "f")]) == 2
    assert "no such NetCDF file" in capsys.readouterr().err


def test_schema_stage_prints_the_schema(capsys):
    assert main(["schema"]) == 0
    assert "bifurcation" in capsys.readouterr().out


def test_a_malformed_config_file_is_one_line_naming_file_and_line(tmp_path, capsys):
    bad = tmp_path / "f.yaml"
    bad.write_text("solver:\n  atol: [1.0e-10\n  rtol: 1.0e-10\n")
    assert main(["simulate", "--config", str(bad), "--x0", "0.1", "--cycles", "1"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "f.yaml: line" in err and "Traceback" not in err
    assert main(["simulate", "--config-json", "{bad", "--x0", "0.1", "--cycles", "1"]) == 2
    assert "config JSON: line 1" in capsys.readouterr().err


def test_the_top_level_and_the_policy_help_show_examples_and_where_the_documentation_is(capsys):
    for argv in (["--help"], ["policy", "--help"]):
        with pytest.raises(SystemExit):
            main(argv)
        out = capsys.readouterr().out
        assert "examples:\n  bubblerep " in out, argv
    with pytest.raises(SystemExit):
        main(["--help"])
    out = capsys.readouterr().out
    assert "docs/reference/cli.md" in out and "10.1016/j.ultsonch.2025.107290" in out


def test_the_reference_generator_stands_beside_the_app():
    from bubblerep.cli.app import COMMAND_MODULES

    assert "bubblerep.cli.reference" not in {m.__name__ for m in COMMAND_MODULES}
    exe = Path(sys.executable).with_name("bubblerep-reference")
    proc = subprocess.run([exe, "--help"], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0 and "example" in proc.stdout


def test_the_robustness_stage_plays_any_named_policies_and_refuses_none(capsys):
    assert main(["robustness", "--out", "r.nc", "--csv", "r.csv"]) == 2
    err = capsys.readouterr().err
    assert "no policy to play" in err and len(err.strip().splitlines()) == 1
    assert main(["robustness", "--nominal", "models/case_study_policy.pt",
                 "--policy", "nominal=models/robust_policy.pt", "--out", "r.nc", "--csv", "r.csv"]) == 2
    assert "is taken by --nominal" in capsys.readouterr().err
