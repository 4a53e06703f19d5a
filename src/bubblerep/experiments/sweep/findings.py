"""The paper's six training findings (Section 3.1), written once: as comparisons between networks, with their
criteria in words. The sweep judges them on its one seed (:func:`one_seed_findings`), the statistics stage on
many seeds (:mod:`bubblerep.experiments.sweep_statistics.findings`), and the claims table loops over them.

"Better" is the final EMA return (and, for Tanh, also the shorter final EMA episode length); "converged" is a
late training success of at least :data:`CONVERGED_SUCCESS`.
"""

from __future__ import annotations

from dataclasses import dataclass

CONVERGED_SUCCESS = 0.5  # late training success at which a run counts as converged

Network = tuple[str, tuple[int, ...]]  # (activation, hidden layers)


@dataclass(frozen=True)
class Comparison:
    """P(X > Y) on ``metric``; ``lower_is_better`` compares -metric (shorter episodes are better)."""

    x: Network
    y: Network
    metric: str
    lower_is_better: bool = False


@dataclass(frozen=True)
class Finding:
    """A paper finding: comparisons that must all hold, or (``threshold``) an absolute bound on a mean."""

    name: str
    criterion: str              # on many seeds (the statistics stage)
    claim_criterion: str        # the claims table's words for the same criterion
    subject: Network            # the network the finding is about (the sweep table's row for it)
    comparisons: tuple[Comparison, ...] = ()
    absolute: tuple[Network, str, float] | None = None  # (network, metric, the mean must lie below this)


def _relu(*layers: int) -> Network:
    return "relu", tuple(layers)


RELU_NETWORKS = (_relu(64, 64), _relu(128, 128), _relu(256, 256), _relu(128, 128, 128), _relu(256, 256, 256),
                 _relu(128))

BEST_RELU, TANH_BEST = _relu(128, 128), ("tanh", (256, 256))


def paper_findings() -> tuple[Finding, ...]:
    """The six training findings of the paper (Section 3.1), as comparisons between networks.

    Returns:
        the findings, each with its criterion in words.
    """
    others = [n for n in RELU_NETWORKS if n != BEST_RELU]
    larger = [_relu(256, 256), _relu(128, 128, 128), _relu(256, 256, 256)]
    return (
        Finding("two hidden layers of 128 is the best ReLU network",
                "P(128-128 > Y) above 0.5 on the final EMA return for every other ReLU network Y",
                "P(128-128 > Y) above 0.5 on the final EMA return, 95 % CI over seeds, for every other ReLU network Y",
                BEST_RELU, tuple(Comparison(BEST_RELU, y, "final_ema_return") for y in others)),
        *(Finding(f"larger ReLU networks did worse ({'-'.join(map(str, y[1]))})",
                  f"P(128-128 > {label(y)}) above 0.5 on the final EMA return",
                  f"P(128-128 > {'-'.join(map(str, y[1]))}) above 0.5 on the final EMA return, 95 % CI over seeds",
                  y, (Comparison(BEST_RELU, y, "final_ema_return"),)) for y in larger),
        Finding("one hidden layer does not converge", "mean late training success of 128 ReLU below 50 %",
                "mean late training success below 50 %, 95 % CI over seeds", _relu(128),
                absolute=(_relu(128), "late_success_rate", CONVERGED_SUCCESS)),
        Finding("Tanh converges slightly better, with the shortest episodes (256-256)",
                "P(256-256 Tanh > Y) above 0.5 on the final EMA return and on the final EMA episode length "
                "(shorter is better) for every ReLU network Y",
                "P(256-256 Tanh > Y) above 0.5 on the final EMA return and episode length, 95 % CI over seeds, "
                "for every ReLU network Y", TANH_BEST,
                tuple(Comparison(TANH_BEST, y, metric, metric == "final_ema_length")
                      for y in RELU_NETWORKS for metric in ("final_ema_return", "final_ema_length"))),
    )


def label(net: Network) -> str:
    """A network as the tables name it.

    Args:
        net: (activation, hidden layers).

    Returns:
        e.g. ``128-128 ReLU``.
    """
    activation, layers = net
    return f"{'-'.join(map(str, layers))} {'Tanh' if activation == 'tanh' else 'ReLU'}"


def one_seed_findings(table) -> dict[str, tuple[str, str]]:
    """run -> (the paper's finding about its network, agrees / differs), on the sweep's one seed (or its seeds'
    mean): each comparison holds where X's value beats Y's; a network that is no finding's subject gets the
    first finding that compares it, on those comparisons alone. A run no finding names is left out.

    Args:
        table: the sweep's summary (:func:`~bubblerep.experiments.sweep.summary.summary_table`): ``activation``,
            ``hidden_layers`` (``128-128``), ``run`` and the metrics.

    Returns:
        run -> (finding, verdict); the verdict is ``not computed`` where a network it compares was not trained.
    """
    rows = {(r.activation, tuple(int(n) for n in r.hidden_layers.split("-"))): r for r in table.itertuples()}
    findings = paper_findings()

    def holds(c: Comparison) -> bool | None:
        if c.x not in rows or c.y not in rows:
            return None
        x, y = getattr(rows[c.x], c.metric), getattr(rows[c.y], c.metric)
        return x < y if c.lower_is_better else x > y

    def verdict(finding: Finding, net: Network) -> str:
        if finding.absolute is not None:
            _, metric, bound = finding.absolute
            return "agrees" if getattr(rows[net], metric) < bound else "differs"
        chosen = [c for c in finding.comparisons if net == finding.subject or net in (c.x, c.y)]
        results = [holds(c) for c in chosen]
        if any(r is False for r in results):
            return "differs"
        return "not computed" if any(r is None for r in results) else "agrees"

    out = {}
    for net, row in rows.items():
        about = [f for f in findings if f.subject == net] or [
            f for f in findings if any(net in (c.x, c.y) for c in f.comparisons)][:1]
        if about:
            out[row.run] = (about[0].name, verdict(about[0], net))
    return out
