"""The sweep on many seeds: the criteria on constructed scores, P(X > Y), reproducibility, the stage's tables."""

import json

import numpy as np
import pytest
import xarray as xr
from scipy import stats

from bubblerep.experiments.sweep_statistics import bootstrap as bs
from bubblerep.experiments.sweep_statistics import findings as sf
from bubblerep.experiments.sweep_statistics import summary as st
from bubblerep.params import ParameterError

RESAMPLES = 2000


def test_probability_of_improvement_is_mann_whitney_u_over_the_pairs():
    rng = np.random.default_rng(3)
    x, y = rng.integers(0, 4, 7).astype(float), rng.integers(0, 4, 5).astype(float)  # with ties
    u = stats.mannwhitneyu(x, y).statistic
    assert bs.probability_of_improvement(x, y) == pytest.approx(u / (x.size * y.size))
    assert bs.probability_of_improvement([1.0, 2.0], [2.0, 1.0]) == 0.5


@pytest.mark.parametrize(("x", "y", "expected"), [
    ([10, 11, 12, 13, 14], [0, 1, 2, 3, 4], sf.REPRODUCED),     # X always better: P = 1, interval [1, 1]
    ([0, 1, 2, 3, 4], [10, 11, 12, 13, 14], sf.CONTRADICTED),   # Y always better
    ([1, 2, 3, 4, 5], [0, 1, 2, 3, 4], sf.UNRESOLVED),          # P = 0.68, its interval spans 0.5
])
def test_the_criteria_on_constructed_scores(x, y, expected):
    point, low, high = bs.improvement_interval(x, y, 0.95, RESAMPLES, bs.generator(0, "test"))
    assert sf.verdict(low, high, sf.CHANCE, finding_above=True) == expected


def test_a_network_of_one_seed_against_several_resamples_the_other_alone():
    # one seed at 1.0 against (0, 2, 0.5): P = 2/3; a resample of the three is all below (P = 1) or all above (0)
    point, low, high = bs.improvement_interval([1.0], [0.0, 2.0, 0.5], 0.95, RESAMPLES, bs.generator(0, "one"))
    assert (point, low, high) == (pytest.approx(2 / 3), 0.0, 1.0)
    flipped = bs.improvement_interval([0.0, 2.0, 0.5], [1.0], 0.95, RESAMPLES, bs.generator(0, "one"))
    assert flipped == (pytest.approx(1 / 3), 0.0, 1.0)
    assert bs.improvement_interval([3.0], [0.0, 2.0, 0.5], 0.95, RESAMPLES, bs.generator(0, "one")) == (1.0, 1.0, 1.0)


def test_an_absolute_bound_below_a_threshold():
    assert sf.verdict(0.2, 0.4, 0.5, finding_above=False) == sf.REPRODUCED
    assert sf.verdict(0.6, 0.9, 0.5, finding_above=False) == sf.CONTRADICTED
    assert sf.verdict(0.3, 0.7, 0.5, finding_above=False) == sf.UNRESOLVED


def test_a_finding_of_several_comparisons_needs_all_and_falls_with_any():
    assert sf.combined_verdict([sf.REPRODUCED, sf.REPRODUCED]) == sf.REPRODUCED
    assert sf.combined_verdict([sf.REPRODUCED, sf.UNRESOLVED]) == sf.UNRESOLVED
    assert sf.combined_verdict([sf.REPRODUCED, sf.UNRESOLVED, sf.CONTRADICTED]) == sf.CONTRADICTED


def test_seeds_to_resolve_scales_the_interval_as_one_over_sqrt_n():
    # half-width 0.3 toward the threshold, effect 0.1: (0.3 / 0.1)^2 = 9 times the seeds
    assert bs.seeds_to_resolve(0.6, 0.3, 0.9, 0.5, 5) == 45
    assert np.isinf(bs.seeds_to_resolve(0.5, 0.2, 0.8, 0.5, 5))


def log(activation, layers, returns, lengths, successes, config=None):
    return xr.Dataset(
        {"episode_return": ("episode", np.asarray(returns, float)),
         "episode_length": ("episode", np.asarray(lengths, np.int64)),
         "episode_success": ("episode", np.asarray(successes, float))},
        coords={"episode_end_step": ("episode", np.cumsum(lengths))},
        attrs={"config": json.dumps(config or {"agent": {"activation": activation, "hidden_layers": list(layers)}})})


def constructed_sweep(seeds=(1, 2, 3, 4, 5)):
    """128-128 ReLU clearly best, the larger ReLU networks mixed, 128 ReLU never converging, Tanh mixed."""
    rng = np.random.default_rng(0)
    level = {("relu", (64, 64)): 20, ("relu", (128, 128)): 90, ("relu", (256, 256)): 60,
             ("relu", (128, 128, 128)): 30, ("relu", (256, 256, 256)): 85, ("relu", (128,)): 10,
             ("tanh", (128, 128)): 40, ("tanh", (256, 256)): 88}
    out = {}
    for (activation, layers), mean in level.items():
        run = f"{activation}_{'_'.join(map(str, layers))}"
        for seed in seeds:
            ret = mean + 8 * rng.standard_normal()
            success = float(mean > 50)
            out.setdefault(run, {})[seed] = log(activation, layers, [ret] * 40, [12 - mean // 10] * 40,
                                                [success] * 40)
    return out


def statistics(logs):
    scores = {s: (0.9 + 0.01 * s, 300.0 if s != 2 else np.nan) for s in (1, 2, 3, 4, 5)}
    return st.statistics_dataset(logs, scores, 1, alpha=0.5, confidence=0.95, resamples=RESAMPLES, seed=0,
                                 curve_points=11)


def test_the_stage_on_a_constructed_sweep_gives_each_finding_its_verdict():
    frames = st.tables(statistics(constructed_sweep()))
    verdicts = dict(zip(frames["finding"].finding, frames["finding"].verdict))
    assert verdicts["one hidden layer does not converge"] == sf.REPRODUCED
    assert verdicts["larger ReLU networks did worse (128-128-128)"] == sf.REPRODUCED
    assert verdicts["two hidden layers of 128 is the best ReLU network"] in (sf.UNRESOLVED, sf.REPRODUCED)
    # Tanh 256-256 loses clearly to nobody on the return but its episodes are longer than 128-128's? no:
    # lengths are 12 - mean // 10, so 128-128 (90) has length 3 and Tanh 256-256 (88) length 4: contradicted
    assert verdicts["Tanh converges slightly better, with the shortest episodes (256-256)"] == sf.CONTRADICTED
    headline = frames["headline"].set_index("quantity")
    assert headline.loc["case_cycles", "seeds_with_value"] == 4 and headline.loc["grid_success", "selected"] == 0.91
    markdown = st.markdown_tables(frames)
    assert "**reproduced**" in markdown and "| grid_success | 5 (5) |" in markdown


def test_the_runs_come_in_the_sweeps_order_and_every_seed_reaches_the_curves_last_point():
    ds = statistics(constructed_sweep())  # the runs' episodes differ in length, so their last steps differ
    assert list(ds.run.values) == ["relu_128", "relu_64_64", "relu_128_128", "relu_256_256", "relu_128_128_128",
                                   "relu_256_256_256", "tanh_128_128", "tanh_256_256"]
    assert list(ds.network_run.values) == list(ds.run.values)
    assert np.isfinite(ds.ema_return.isel(global_step=-1)).all()


def test_two_runs_of_the_stage_give_identical_numbers():
    a, b = statistics(constructed_sweep()), statistics(constructed_sweep())
    xr.testing.assert_identical(a, b)


def test_a_committed_run_on_another_config_is_refused():
    stored = {"agent": {"hidden_layers": [64]}, "training": {"seed": 1, "checkpoint_every_env_steps": 5000}}
    st.check_run_config(stored, {"agent": {"hidden_layers": [64]}, "training": {"seed": 1}}, "run")
    with pytest.raises(ParameterError, match="sections agent differ"):
        st.check_run_config(stored, {"agent": {"hidden_layers": [128]}, "training": {"seed": 1}}, "run")


def test_the_figures_render(tmp_path):
    from bubblerep.plots import sweep_statistics as plots
    from bubblerep.plots.style import save_figure

    ds = statistics(constructed_sweep())
    for name, plot in plots.FIGURES.items():
        written = save_figure(plot(ds, confidence=0.95, resamples=200, seed=0), tmp_path / name, dpi=60)
        assert all(p.stat().st_size > 0 for p in written)


def test_every_shipped_run_is_the_job_todays_paper_config_would_run():
    """The committed runs (docs/sweep/seeds, read by runs_from: committed) stay valid only while the paper
    config trains them the same way; a policy shipped beside its log matches its card."""
    import hashlib
    from pathlib import Path

    from bubblerep.config import read_config, validate_config
    from bubblerep.io import load_netcdf
    from bubblerep.params import results_only

    root = Path(__file__).resolve().parents[1]
    raw = read_config(root / "config" / "config.yaml")
    cfg = validate_config(raw)
    shipped = sorted((root / "docs" / "sweep" / "seeds").glob("*/seed*/episodes.nc"))
    assert shipped, "no shipped runs"
    for path in shipped:
        run, seed = path.parent.parent.name, int(path.parent.name.removeprefix("seed"))
        assert run in cfg.sweep.runs and seed in cfg.sweep_statistics.seeds, path
        log = load_netcdf(path)
        st.check_run_config(json.loads(log.attrs["config"]), cfg.sweep.run_config(results_only(raw), run, seed),
                            str(path))
        assert log.attrs["trained_on"] and log.sizes["episode"] > 0 and "step" not in log.dims
        card = path.with_name("policy.json")
        if card.is_file():
            assert json.loads(card.read_text())["policy_sha256"] == hashlib.sha256(
                path.with_name("policy.pt").read_bytes()).hexdigest()


def test_the_committed_statistics_are_those_of_the_shipped_runs():
    """docs/sweep/statistics/statistics.nc: its per-job metrics and curves recomputed from docs/sweep/seeds."""
    from pathlib import Path

    import yaml

    from bubblerep.io import load_netcdf

    root = Path(__file__).resolve().parents[1]
    committed = load_netcdf(root / "docs" / "sweep" / "statistics" / "statistics.nc")
    logs = {}
    for path in sorted((root / "docs" / "sweep" / "seeds").glob("*/seed*/episodes.nc")):
        logs.setdefault(path.parent.parent.name, {})[int(path.parent.name.removeprefix("seed"))] = load_netcdf(path)
    alpha = committed.attrs["ema_alpha"]
    assert alpha == yaml.safe_load((root / "config" / "config.yaml").read_text())["figures"]["ema_alpha"]
    jobs = st.job_table(logs, alpha).sel(run=committed.run.values)
    for metric in st.METRICS:
        np.testing.assert_array_equal(jobs[metric].values, committed[metric].values)
    curves = st.curves(logs, alpha, committed.sizes["global_step"]).sel(run=committed.run.values)
    np.testing.assert_array_equal(curves.ema_return.values, committed.ema_return.values)
