# The agents study (docs/results/agents.md): its variants' training jobs (rule train, study "agents") on the
# screening's seeds. Target: agents (not in `all`: it is beyond the paper, and its runs are shipped).

AGENTS = SETTINGS.agents


rule agents_screening:
    message:
        "The agents study's screening: every variant's training jobs"
    input:
        study_files("agents", "log.nc") + study_files("agents", "policy.pt"),
