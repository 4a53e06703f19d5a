# Used automatically by `snakemake` in this folder (a workflow-specific default profile).
cores: 2
# GPU stages (velocity maps) declare resources: gpu=1; one GPU at a time locally
resources:
  - gpu=1
printshellcmds: true
show-failed-logs: true
