# A SLURM cluster (pip install -e ".[cluster]": the SLURM executor plugin). Every job is its own sbatch
# submission with the threads, memory (mem_mb) and time (runtime, minutes) its rule declares: the measured
# peaks and stage times, with margin (workflow/rules/common.smk: MEM_MB, RUNTIME_MIN; a training job's from its
# expected cost). Nothing here assumes a node's size or a GPU: the same profile runs on the 2-CPU local cluster
# (profiles/slurm/local-cluster.sh) and on a real one. The cluster's own settings go on the command line:
#   snakemake --profile profiles/slurm all --default-resources slurm_account=ACC slurm_partition=PART
#   ... --set-threads bifurcation=8 evaluation_map=4 velocity_map=4     (wider nodes: shorter parallel stages)
#   ... fig7 --config velocity_map='{backend: cuda}'                    (the maps ask for gpu=1 themselves)
# (the local default profile is not read when --profile is given)
executor: slurm
jobs: 100                        # the sweep's runs and seeds all at once
latency-wait: 60
rerun-incomplete: true
printshellcmds: true
# squeue, not sacct: without slurmdbd sacct knows no job, and squeue works on every cluster (a finished job
# stays listed MinJobAge seconds, 300 by default)
slurm-status-command: squeue
slurm-init-seconds-before-status-checks: 10
slurm-logdir: logs/slurm         # each job's SLURM log (its reason when SLURM ends it: memory, time)
slurm-keep-successful-logs: true
