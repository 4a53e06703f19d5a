"""The paper's claims against ours: one row per claim, with its criterion and a verdict.

Each check reads the pipeline's results (NetCDF and CSV files under a run's results folder), the
committed benchmark records (sources ``benchmarks/...``) and the committed studies that are not part
of ``all`` (sources ``docs/...``: the sweep on many seeds); a file that is not there makes its claims
``not computed``. Verdicts: ``reproduced`` (the criterion holds), ``differs`` (it does not),
``unresolved`` (a finding judged on many seeds whose interval spans its threshold), ``not computed``.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ... import markdown
from ..sweep.findings import paper_findings

REPRODUCED, DIFFERS, UNRESOLVED, NOT_COMPUTED = "reproduced", "differs", "unresolved", "not computed"
# the sweep on many seeds' verdicts (experiments.sweep_statistics.findings) as claims' verdicts
MANY_SEEDS_VERDICTS = {"reproduced": REPRODUCED, "contradicted": DIFFERS, "unresolved": UNRESOLVED,
                       "not computed": NOT_COMPUTED}


@dataclass(frozen=True)
class Claim:
    claim: str
    paper: str
    criterion: str
    source: str        # the file it is read from: under the results folder, or benchmarks/..., docs/...
    check: Callable[[object], tuple[str, bool | str]]  # loaded file -> (our value as text, criterion holds
    #                                                    or a verdict)


def _load_netcdf(path):
    from ...io import load_netcdf

    return load_netcdf(path)


def _load_csv(path):
    import pandas as pd

    return pd.read_csv(path)


def _load_json(path):
    return json.loads(Path(path).read_text())


LOADERS = {".nc": _load_netcdf, ".csv": _load_csv, ".json": _load_json}


def _end_states(ds):
    """Per (pa0, x0): the mean of the recorded cycle means."""
    return ds.x_mean.mean("cycle").values


def _coexisting(ds):
    ends = _end_states(ds)
    spread = ends.max(axis=1) - ends.min(axis=1)
    window = ds.pa0.values[spread > 0.01]
    return (f"end states spread > 0.01 λ0 for PA0 in [{window.min():.3f}, {window.max():.3f}] bar"
            if window.size else "no PA0 with different end states"), bool(window.size)


def _single_above(ds, pa0=0.44):
    ends = _end_states(ds)[ds.pa0.values >= pa0]
    ok = bool(ends.size) and (ends.max(axis=1) - ends.min(axis=1)).max() < 0.005 and ends.max() < 0.05
    return f"all starts end at {ends.min():.4f}-{ends.max():.4f} λ0 for PA0 >= {pa0} bar", bool(ok)


def _first_row_where(table, column, value):
    rows = table[table[column] == value]
    return rows.iloc[0] if len(rows) else None


# the committed result of `snakemake sweep_statistics` (not in `all`: 40 training jobs)
MANY_SEEDS = "docs/sweep/statistics/findings.csv"


def _many_seeds(finding):
    """A training finding judged on every seed, with what one seed each would have concluded beside it."""
    def check(table):
        row = _first_row_where(table, "finding", finding)
        if row is None:
            raise KeyError(finding)
        ours = (f"{row.verdict} on {row.seeds} seeds ({row.comparisons_reproduced} of {row.comparisons} "
                f"reproduced, {row.comparisons_contradicted} contradicted); one seed each: {row.one_seed_verdicts}")
        if row.verdict == "unresolved":
            ours += f"; about {int(row.seeds_to_resolve)} seeds per network would resolve it"
        return ours, MANY_SEEDS_VERDICTS[row.verdict]
    return check


def _controller(table, name):
    row = _first_row_where(table, "controller", name)
    if row is None:
        raise KeyError(name)
    return row


def _fastest_push(ds, rule):
    """(cycles, amplitude in bar) of the fastest constant push of ``rule`` in a push scan; cycles -1: none."""
    if rule not in ds.rule.values:
        raise KeyError(rule)
    run = ds.sel(rule=rule)
    return int(run.fastest_cycles), float(run.fastest_amplitude_bar)


def _ensemble(cycles):
    from ..evaluate.ensemble import summarise  # at the check: Snakemake imports CLAIMS for the sources

    return summarise(cycles)


def _push(rule):
    """The fastest constant push of ``rule``, judged on its ensemble's median (40 starts 1e-9 λ0 apart)."""
    def check(ds):
        cycles, amplitude = _fastest_push(ds, rule)
        if cycles <= 0:
            return "no constant amplitude arrives", False
        e = _ensemble(ds.fastest_ensemble_cycles.sel(rule=rule).values)
        return f"at {amplitude:g} bar: {e.text()}", bool(np.isfinite(e.median) and abs(e.median / 2150 - 1) <= 0.2)
    return check


def _case_cycles(ds, controller):
    if controller not in ds.controller.values:
        raise KeyError(controller)
    return _ensemble(ds.ensemble_cycles.sel(controller=controller).values)


def _case_study(ds):
    e = _case_cycles(ds, "policy")
    return e.text(), bool(0 < e.median <= 1.2 * 2150 / 7.2)


def _case_study_seeds(ds):
    """The case-study network's every seed, each as an ensemble: judged on all their members together."""
    pooled = _ensemble(ds.ensemble_cycles.values.ravel())
    per_seed = "; ".join(f"seed {seed}: {_ensemble(ds.ensemble_cycles.sel(seed=seed).values).text()}"
                         for seed in ds.seed.values)
    return (f"{len(ds.seed)} seeds x {ds.sizes['member']} members: {pooled.text()} ({per_seed})",
            bool(0 < pooled.median <= 1.2 * 2150 / 7.2))


def _push_over_agent(ds):
    push, agent = _case_cycles(ds, "constant_push"), _case_cycles(ds, "policy")
    if not (np.isfinite(push.median) and np.isfinite(agent.median)):
        return "the push's or the agent's ensemble median never arrives", False
    ratio = push.median / agent.median
    return (f"{ratio:.1f}× on the ensembles' medians ({push.median:.0f} / {agent.median:.0f} cycles; unperturbed "
            f"{push.unperturbed:.0f} / {agent.unperturbed:.0f})"), abs(ratio / 7.2 - 1) <= 0.2


def _point2_optimum(ds, paper=(1.0, 0.8)):
    """Fig. 7's point 2 on the ensemble: the median distance of the members' optima from the paper's."""
    at = ds.sel(point=2)
    optima = at.optimum_pa_bar.values
    distance = np.hypot(optima[:, 0] - paper[0], optima[:, 1] - paper[1])
    near = int((distance <= 0.1).sum())
    median = np.median(optima, axis=0)
    return (f"median optimum ({median[0]:.2f}, {median[1]:.2f}) bar over {distance.size} members, {near} of them "
            f"within 0.1 bar of ({paper[0]:g}, {paper[1]:g}); member 0 ({optima[0, 0]:.2f}, {optima[0, 1]:.2f})",
            bool(np.median(distance) <= 0.1))


def _robust(table):
    combined = table[table.perturbation == "combined"].set_index("policy")
    if "robust" not in combined.index:
        raise KeyError("robust")
    robust, nominal = combined.loc["robust"], combined.loc["nominal"] if "nominal" in combined.index else None
    beside = f"; the nominal policy {nominal.success_mean:.1%}" if nominal is not None else ""
    return (f"robust policy {robust.success_mean:.1%} (seeds {robust.success_min:.1%}-{robust.success_max:.1%})"
            f"{beside}", robust.success_mean >= 0.9)


def _agents_goals(table):
    """The agents study's chosen variant on the goals (docs/results/agents.md): every seed's grid and case
    study, the shipped seed's speed against the direct search and its action at Fig. 7's point 1."""
    seeds = table[table.policy != "recipe"]
    shipped = seeds[seeds.shipped.astype(bool)]
    if seeds.empty or len(shipped) != 1:
        raise KeyError("the chosen variant's seeds and one shipped seed")
    best = shipped.iloc[0]
    median_ratio = float(seeds.steps_over_search.median())
    case_ok = bool(((seeds.case_median_cycles <= 300) & (seeds.case_reached >= 0.95 * seeds.case_members)).all())
    ok = (seeds.grid_success.min() >= 0.98 and seeds.grid_success.mean() >= 0.99 and best.cells_search_only == 0
          and best.steps_over_search <= 1.0 and median_ratio <= 1.1 and case_ok and best.point1_over_optimum >= 0.9)
    return (f"{len(seeds)} seeds: grid {seeds.grid_success.min():.1%}-{seeds.grid_success.max():.1%}; the shipped "
            f"{best.policy} {best.steps_over_search:.2f} × the search's steps (seeds' median {median_ratio:.2f}), "
            f"point 1 {best.point1_over_optimum:.0%}; case study {seeds.case_reached.min()}-"
            f"{seeds.case_reached.max()} of {best.case_members} arriving, medians "
            f"{seeds.case_median_cycles.min():.0f}-{seeds.case_median_cycles.max():.0f} cycles"), bool(ok)


def _pair_cost(table):
    """The two-bubble study (docs/results/two-bubbles.md): the cheapest search that reaches as many of the
    sample as the policy, its decision cost against the policy's forward pass, beside one bubble's search's."""
    rows = table[table.configurations_set == "sample"]
    if rows.empty:
        raise KeyError("the sample's row")
    r = rows.iloc[0]
    pair, one = float(r.benchmark_search_over_policy_cost), float(r.benchmark_one_bubble_search_over_policy_cost)
    matched = (f"the cheapest search reaching as many ({r.costed_search}, {r.costed_simulations_per_decision:.0f} "
               f"simulations)" if r.matching_search != "none" else
               f"no search played reaches as many; the costliest ({r.costed_search}) reaches {r.costed_search_reached}")
    return (f"the policy reaches {r.policy_reached} of {r.configurations} (the search {r.search_reached}); {matched}: "
            f"{r.benchmark_search_ms_per_decision:.0f} ms a decision, {pair:.3g} × the policy's "
            f"{r.benchmark_policy_ms_per_decision:.3f} ms; one bubble's search {one:.3g} ×"), bool(pair > one)


def _universal(table):
    """The universal policy at every exact R0 of the robustness stage (its training range, R0 (1 +- 10 %))."""
    rows = table[(table.policy == "universal") & table.perturbation.isin(["nominal", "radius"])]
    if rows.empty:
        raise KeyError("universal")
    worst = rows.loc[rows.success_mean.idxmin()]
    return (f"universal policy {rows.success_mean.min():.1%}-{rows.success_mean.max():.1%} over {len(rows)} sizes "
            f"(worst at R0 x {1 + worst.level:g})", bool(rows.success_mean.min() >= 0.95))


CLAIMS = [
    Claim("resonance radius at f0 = 25 kHz", "131 µm", "within 1 µm", "linear_theory.nc",
          lambda d: (f"{d.resonance_radius.values[0]:.1f} µm", abs(d.resonance_radius.values[0] - 131) <= 1)),
    Claim("resonance radius at f1 = 50 kHz", "66 µm", "within 1 µm", "linear_theory.nc",
          lambda d: (f"{d.resonance_radius.values[1]:.1f} µm", abs(d.resonance_radius.values[1] - 66) <= 1)),
    Claim("pressure antinodes in the window: f0 at 0.25, f1 at 0.125 (x/λ0)", "0.25, 0.125", "to 1e-9",
          "linear_theory.nc", lambda d: (", ".join(f"{v:g}" for v in d.antinode.values.ravel()),
                                         np.allclose(sorted(d.antinode.values.ravel()), [0.125, 0.25], atol=1e-9))),
    Claim("Fig. 2: an intermediate equilibrium between the antinodes at low PA0", "between 0.125 and 0.25",
          "every start ends in (0.125, 0.25) λ0 at the lowest PA0", "bifurcation/pa1_0.100bar.nc",
          lambda d: (f"{_end_states(d)[0].min():.4f}-{_end_states(d)[0].max():.4f} λ0 at PA0 = {d.pa0.values[0]:g} bar",
                     bool(((_end_states(d)[0] > 0.125) & (_end_states(d)[0] < 0.25)).all()))),
    Claim("Fig. 2: co-existing solutions at intermediate PA0", "yes (yellow box)",
          "some PA0 with end states differing by > 0.01 λ0", "bifurcation/pa1_0.100bar.nc", _coexisting),
    Claim("Fig. 2: a single stable solution above PA0 = 0.43 bar, 'around x/λ0 = 0.4'",
          "one solution; 0.4 (read as 0.04: the note below the claims table)",
          "starts agree to 0.005 λ0 and end below 0.05 λ0",
          "bifurcation/pa1_0.100bar.nc", _single_above),
    Claim("from 0.05, high PA0 and zero PA1 push the bubble 'rapidly around 0.082'", "0.082",
          "one step at (1, 0) bar ends within 0.002 λ0 of 0.082", "velocity_maps/point1.nc",
          lambda d: (f"{float(d.x_final.sel(pa0=1.0, pa1=0.0, method='nearest')):.4f} λ0",
                     abs(float(d.x_final.sel(pa0=1.0, pa1=0.0, method="nearest")) - 0.082) <= 0.002)),
    *(Claim(finding.name, "yes", finding.claim_criterion, MANY_SEEDS, _many_seeds(finding.name))
      for finding in paper_findings()),
    Claim("the RL agent reaches the target from 97 % of the (x0, x_T) map", "97 %", "success >= 95 %",
          "evaluate/controllers.csv",
          lambda t: (f"{_controller(t, 'policy').success:.1%} of {_controller(t, 'policy').map_points}²",
                     _controller(t, "policy").success >= 0.95)),
    Claim("... in under 15 steps", "< 15 steps", "the reached cells need at most 15 steps (>= 95 % within 15)",
          "evaluate/controllers.csv",
          lambda t: (f"{_controller(t, 'policy').success_within_15_steps:.1%} within 15 steps, mean "
                     f"{_controller(t, 'policy').mean_steps_to_target:.2f}",
                     _controller(t, "policy").success_within_15_steps >= 0.95)),
    Claim("the RL agent does the case study 0.05 → 0.25 in about 300 cycles (2150 / 7.2)", "≈ 300 cycles",
          "the ensemble's median (starts 1e-9 λ0 apart) at most 20 % above 2150 / 7.2 = 299 cycles",
          "evaluate/case_study.nc", _case_study),
    Claim("... on every seed of the case-study network", "≈ 300 cycles",
          "the median over every seed's ensemble together at most 20 % above 299 cycles",
          "evaluate/case_study_seeds.nc", _case_study_seeds),
    Claim("the RL agent moves the bubble within the shortest time", "shortest time",
          "mean steps at most 1.25 × the one-step direct search's, on the cells both reach",
          "evaluate/controllers.csv",
          lambda t: (f"{_controller(t, 'policy').steps_over_direct_search:.2f} × the direct search's steps "
                     f"({_controller(t, 'policy').cells_both_reach} cells)",
                     _controller(t, "policy").steps_over_direct_search <= 1.25)),
    Claim("the naive approach (a constant push) needs 2150 cycles from 0.05 to 0.25", "2150 cycles",
          "the fastest push of the 25 kHz component alone (the paper's reading), its ensemble's median within 20 % "
          "of 2150", "evaluate/push_scan.nc", _push("single_component")),
    Claim("... read as: each step the component pushing toward the target, the faster one", "2150 cycles",
          "the fastest such push, its ensemble's median within 20 % of 2150", "evaluate/push_scan.nc",
          _push("faster_component")),
    Claim("... 7.2 times the RL agent's time", "7.2×",
          "the 25 kHz push's fastest over the agent's case-study cycles, the ensembles' medians, within 20 % of 7.2",
          "evaluate/case_study.nc", _push_over_agent),
    Claim("Fig. 7, point 1: the direct search and the agent agree", "same action",
          "the agent within 0.1 bar of the optimum, at >= 90 % of its velocity", "velocity_maps/summary.csv",
          lambda t: (f"agent ({t.agent_pa0_bar[0]:.2f}, {t.agent_pa1_bar[0]:.2f}) vs optimum "
                     f"({t.optimum_pa0_bar[0]:.2f}, {t.optimum_pa1_bar[0]:.2f}) bar, {t.agent_over_optimum[0]:.0%}",
                     bool(np.hypot(t.agent_pa0_bar[0] - t.optimum_pa0_bar[0], t.agent_pa1_bar[0] - t.optimum_pa1_bar[0])
                          <= 0.1 and t.agent_over_optimum[0] >= 0.9))),
    Claim("Fig. 7, point 2: the direct search's optimum at (1.0, 0.8) bar", "(1.0, 0.8) bar",
          "the members' optima (point 2 of the case-study ensemble, a coarse map each) a median 0.1 bar or less "
          "from (1.0, 0.8)", "velocity_maps/ensemble.nc", _point2_optimum),
    Claim("journal version: the RL agent performs well under domain randomisation", "robust",
          "the robust policy's success under all perturbations at its training ranges >= 90 %",
          "robustness/summary.csv", _robust),
    Claim("outlook: 'to develop universal control one can extend the observation vector with an equilibrium "
          "bubble size'", "proposed, not done", "the universal policy (R0 observed) >= 95 % of the grid at every "
          "R0 of its training range", "robustness/summary.csv", _universal),
    Claim("beyond the paper: an agent at least as fast as the direct search, on every seed (the outlook names PPO)",
          "not done", "the agents study's pick, every seed >= 98 % of the 21 × 21 grid (mean >= 99 %) and its case "
          "study's median <= 300 cycles with >= 95 % arriving; the shipped seed <= 1.00 × the search's steps on "
          "every cell the search reaches (the seeds' median <= 1.10 ×), point 1 >= 90 % of the optimum",
          "docs/agents/goals.csv", _agents_goals),
    Claim("conclusion: the direct search's computation time 'scales unfavourably' when a secondary bubble is "
          "added, compared to the network inference", "stated, not measured",
          "on two coupled bubbles, the cheapest search that reaches as many of the fixed sample as the policy costs "
          "more policy decisions per decision than one bubble's search does (benchmarks/results/two_bubbles.json)",
          "docs/two_bubbles/comparison.csv", _pair_cost),
    Claim("policy inference: 1.2 ms per decision (GPU, with transfer)", "1.2 ms", "ours at most 1.2 ms (CPU)",
          "benchmarks/policy_inference.json",
          lambda r: (f"{r['single_obs_ms']:.3f} ms (one observation, one CPU thread)", r["single_obs_ms"] <= 1.2)),
    Claim("a 256 × 256 direct-search map takes 4-5 s (GTX 1070)", "4-5 s",
          "ours: the CUDA time where measured, else the 2-core CPU time, at most 5 s", "benchmarks/velocity_map.json",
          lambda r: ((f"{r['cuda_s']:.2f} s on {r['cuda_device']}" if r.get("cuda_s") is not None
                      else f"{r['cpu_2threads_s']:.0f} s on 2 CPU cores (no GPU run yet)"),
                     (r["cuda_s"] if r.get("cuda_s") is not None else r["cpu_2threads_s"]) <= 5.0)),
]


def evaluate_claims(results: str | Path, benchmarks: str | Path, repository: str | Path = "."):
    """The claims table: every quantitative claim of the paper against what the committed results give.

    Args:
        results: the results folder of one config (``results/paper``).
        benchmarks: the folder of the benchmark records (``benchmarks/results``).
        repository: the checkout whose ``docs/`` holds the committed studies.

    Returns:
        a pandas DataFrame with columns claim, paper, ours, criterion, verdict, source.
    """
    import pandas as pd

    rows, cache = [], {}
    for c in CLAIMS:
        if c.source.startswith("benchmarks/"):
            path = Path(benchmarks) / Path(c.source).name
        else:
            path = (Path(repository) if c.source.startswith("docs/") else Path(results)) / c.source
        try:
            if path not in cache:
                cache[path] = LOADERS[path.suffix](path)
            ours, ok = c.check(cache[path])
            verdict = ok if isinstance(ok, str) else (REPRODUCED if ok else DIFFERS)
        except (FileNotFoundError, KeyError) as err:
            ours, verdict = f"({type(err).__name__}: {err})", NOT_COMPUTED
        rows.append({"claim": c.claim, "paper": c.paper, "ours": ours, "criterion": c.criterion,
                     "verdict": verdict, "source": c.source})
    return pd.DataFrame(rows)


def markdown_table(table) -> str:
    """The claims page's table (docs/results/claims.md).

    Args:
        table: :func:`evaluate_claims`'s DataFrame.

    Returns:
        the Markdown table.
    """
    return markdown.table(["claim", "paper", "ours", "criterion", "verdict", "from"],
                          [(r.claim, r.paper, r.ours, r.criterion, f"**{r.verdict}**", f"`{r.source}`")
                           for r in table.itertuples()])
