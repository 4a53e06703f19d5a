"""A tiny end-to-end run of the Snakemake DAG in a temporary folder, and its rerun behaviour."""

import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from bubblerep.io import load_netcdf

ROOT = Path(__file__).resolve().parents[1]
TINY = {
    "bifurcation": {"pa1_bar": [0.1], "pa0_steps": 3, "x0_over_lambda": [0.1, 0.15], "transient_cycles": 6,
                    "recorded_cycles": 3, "progress_chunk_cycles": 3},
    "linear_theory": {"points": 41},
    "figures": {"dpi": 50},
}


def snakemake(workdir: Path, config: dict, *args: str) -> subprocess.CompletedProcess:
    configfile = workdir / "config.yaml"
    configfile.write_text(yaml.safe_dump(config))
    cmd = [sys.executable, "-m", "snakemake", "--snakefile", str(ROOT / "Snakefile"), "--directory", str(workdir),
           "--configfile", str(configfile), "--cores", "2", *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=900)


def jobs_to_run(proc: subprocess.CompletedProcess) -> set[str]:
    """Rule names of the dry run's job-stats table."""
    table = proc.stdout.split("Job stats:", 1)[1].split("total", 1)[0]
    return set(re.findall(r"^(\w+)\s+\d+\s*$", table, flags=re.M))


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    path = tmp_path_factory.mktemp("dag")
    proc = snakemake(path, TINY, "fig1", "fig2")
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return path


def test_tiny_run_renders_both_figures(workdir):
    for stem in ("fig1_linear_theory", "fig2_bifurcation"):
        for ext in ("png", "pdf"):
            assert (workdir / "figures" / f"{stem}.{ext}").stat().st_size > 1000
    ds = load_netcdf(workdir / "results" / "bifurcation" / "pa1_0.100bar.nc")
    assert dict(ds.x_mean.sizes) == {"pa0": 3, "x0": 2, "cycle": 3}
    assert list(ds.cycle.values) == [6, 7, 8]
    assert (ds.status == 0).all() and ds.x_mean.notnull().all()
    assert ds.pa0.attrs["units"] == "bar" and "config_hash" in ds.attrs
    assert (workdir / "logs" / "bifurcation" / "pa1_0.100bar.log").exists()


def test_second_dry_run_has_nothing_to_do(workdir):
    proc = snakemake(workdir, TINY, "-n", "fig1", "fig2")
    assert proc.returncode == 0
    assert "Nothing to be done" in proc.stdout + proc.stderr


def test_changed_bifurcation_key_reruns_only_bifurcation_and_fig2(workdir):
    changed = {**TINY, "bifurcation": {**TINY["bifurcation"], "transient_cycles": 7}}
    proc = snakemake(workdir, changed, "-n", "fig1", "fig2")
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert jobs_to_run(proc) == {"bifurcation", "fig2"}


def test_changed_figure_key_reruns_only_figures(workdir):
    changed = {**TINY, "figures": {"dpi": 60}}
    proc = snakemake(workdir, changed, "-n", "fig1", "fig2")
    assert jobs_to_run(proc) == {"fig1", "fig2"}


def test_bad_config_is_rejected_before_any_job(tmp_path):
    bad = {**TINY, "bifurcation": {**TINY["bifurcation"], "x0_over_lambda": [0.1, 0.9]}}
    proc = snakemake(tmp_path, bad, "-n", "fig2")
    assert proc.returncode != 0
    assert "x0_over_lambda" in proc.stdout + proc.stderr
    assert not (tmp_path / "results").exists()
