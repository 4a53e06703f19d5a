# The local defaults: Snakemake picks this folder up by itself (profiles/default beside the
# Snakefile), so a plain `snakemake all` uses them; `--workflow-profile none` turns them off.
cores: 2
# GPU stages (velocity maps on CUDA) declare resources: gpu=1; one GPU at a time locally
resources:
  - gpu=1
# a job killed mid-way left its outputs marked incomplete: rerun it (training resumes from its checkpoint)
rerun-incomplete: true
printshellcmds: true
show-failed-logs: true
