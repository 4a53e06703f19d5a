# A SLURM cluster (pip install -e ".[cluster]": the SLURM executor plugin). Every job is its own
# sbatch submission, sized below; set the account/partition of your cluster, e.g.
#   snakemake --profile profiles/slurm all --default-resources slurm_account=ACC slurm_partition=PART
# The velocity maps run on a GPU node with the CUDA backend:
#   snakemake --profile profiles/slurm fig7 --config velocity_map='{backend: cuda}'
# (the local default profile is not read when --profile is given; --workflow-profile none is implied)
executor: slurm
jobs: 100                        # the sweep's runs and seeds all at once
latency-wait: 60
rerun-incomplete: true
printshellcmds: true
default-resources:
  runtime: 30                    # minutes
  mem_mb: 2000
set-resources:
  train:                         # one training run: ~15 min on a 2.6 GHz core (docs: Training sweep)
    runtime: 90
    mem_mb: 3000
  policy_grid:
    runtime: 30
  bifurcation:                   # 755 runs x 8448 cycles on the job's threads
    runtime: 60
  evaluation_map:                # the 101 x 101 map of one controller
    runtime: 60
  push_scan:
    runtime: 30
  velocity_map:                  # 256 x 256 cells: seconds on a GPU, minutes on 2 CPU threads
    runtime: 20
    mem_mb: 8000
    slurm_extra: "'--gres=gpu:1'"
set-threads:
  bifurcation: 8                 # its runs are independent: more threads, shorter job
  evaluation_map: 4
  velocity_map: 4
