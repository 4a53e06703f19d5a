"""The agents study (docs/results/agents.md): which algorithm and recipe controls the bubble best, screened on
two seeds and judged on its own training evaluations against the paper's recipe."""
