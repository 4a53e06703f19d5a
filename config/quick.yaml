# The same DAG as config/config.yaml in about 5 minutes (286 s from a clean clone, numba cache empty, 2 AMD EPYC cores):
#   snakemake --cores 2 all --configfile config/quick.yaml
# Only the sizes shrink. Under Snakemake this file is merged into config/config.yaml: a key not
# given here takes the paper config's value (Snakemake reads config/config.yaml first), and a run
# set's runs given here replace the paper's whole (bubblerep.config.replace_run_sets), so every
# target trains at this file's sizes. Given alone to a bubblerep command (--config), a key not given
# takes the package default (docs/reference/configuration.md): hence the paper's physics, solver,
# reward and optimizer are set below where they differ from the defaults.

run_name: quick                  # outputs under results/quick/ etc.: the paper run stays

bifurcation:
  pa1_bar: [0.1]
  pa0_start_bar: 0.1
  pa0_stop_bar: 0.6
  pa0_steps: 26                  # paper: 151
  x0_over_lambda: [0.075, 0.125, 0.175]  # paper: 5 positions
  transient_cycles: 1024         # paper: 8192
  recorded_cycles: 64            # paper: 256

figures:
  dpi: 150
  fig4_best_by: return           # as the paper config

solver:
  method: dop853                 # as the paper config

env:                             # the paper config's terminal reward
  success_reward: 100.0
  failure_penalty: -100.0

agent:
  fused_adam: true               # as the paper config

training:
  total_env_steps: 2000          # paper-scale training takes hours: docs/learning.md
  num_envs: 4
  learning_starts: 256
  eval_every_env_steps: 1000
  eval_grid_points: 3
  policy_selection: best         # as the paper config

sweep:                           # four of the paper's eight networks, one seed each: Figs. 3-4 keep both panels
  runs:
    relu_128:     {agent: {hidden_layers: [128], activation: relu}}
    relu_128_128: {agent: {hidden_layers: [128, 128], activation: relu}}
    relu_256_256: {agent: {hidden_layers: [256, 256], activation: relu}}
    tanh_256_256: {agent: {hidden_layers: [256, 256], activation: tanh}}  # the case-study network

evaluation:
  map_points: 11                 # paper: 101
  max_steps: 20
  push_pa_start_bar: 0.13        # paper: 0.05 ... 1.0 in 96 steps
  push_pa_stop_bar: 0.15
  push_pa_steps: 3
  push_max_steps: 400
  search_candidates: 5           # paper: 11
  search_map_points: 6           # paper: 11 (on the map's cells: 10 a multiple of 5)
  case_max_steps: 40
  case_ensemble_members: 8       # paper: 40 starts 1e-9 lambda0 apart per controller

velocity_map:
  pa0_points: 32                 # paper: 256
  pa1_points: 32
  ensemble_members: 4            # paper: 16 members' states at points 2-4...
  ensemble_points: 8             # ... a 64 x 64 map at each

ablation:                        # snakemake learning_ablation --configfile config/quick.yaml: a few minutes
  seeds: [1]
  eval_grid_points: 5
  eval_max_steps: 15
  runs:
    table1:                      # the shaped reward alone, as the paper config's table1 row
      env: {success_reward: 0.0, failure_penalty: -1.0}
      agent: {exploration_noise: 0.1, success_end: absorbing}
    noise_bootstrap:
      env: {success_reward: 0.0, failure_penalty: -1.0}
      agent: {exploration_noise: 1.0, success_end: bootstrap}

robustness:                      # paper: a 21 x 21 grid, 4 radius, 3 amplitude-error and 3 noise levels, 2 seeds
  runs:                          # the paper's robust and universal runs at this file's training size
    robust:
      randomization: {radius_relative_spread: 0.05, amplitude_error: 0.1, position_noise_over_lambda: 0.002}
    universal:
      env: {observe_radius: true}
      randomization: {radius_relative_spread: 0.1, amplitude_error: 0.1, position_noise_over_lambda: 0.002}
      training: {eval_radii_um: [54.0, 60.0, 66.0]}
  universal_run: universal
  eval_grid_points: 5
  radius_levels: [-0.05, 0.05]
  amplitude_error_levels: [0.1]
  position_noise_levels: [0.002]
  noise_seeds: [1]

chaos:                           # paper: 64 x 64 amplitude pairs from rest at 0.05, 0.125, 0.2; the policy on 21 x 21
  pa_points: 8
  x0_over_lambda: [0.05, 0.2]
  grid_points: 5

agents:                          # snakemake agents --configfile config/quick.yaml: each SB3 algorithm once, 1000 steps
  seeds: [1]
  runs:
    ppo:         {agent: {algorithm: ppo, rollout_steps: 32}, training: {total_env_steps: 1000}}
    sac:         {agent: {algorithm: sac}, training: {total_env_steps: 1000}}
    rppo:        {agent: {algorithm: recurrent_ppo, rollout_steps: 32}, training: {total_env_steps: 1000}}
    sb3_ddpg:    {agent: {algorithm: sb3_td3}, training: {total_env_steps: 1000}}
  cross_check: sb3_ddpg
  chosen: sac                    # so that snakemake agents_goals runs here too (the paper config's waits for the pick)
  eval_grid_points: 5

two_bubbles_study:               # snakemake two_bubbles --configfile config/quick.yaml: 8 configurations, 6 steps
  seeds: [1]
  runs:                          # the paper config's learner (SB3's SAC: the sb3 extra), at the quick size
    sac: {agent: {algorithm: sac}, training: {total_env_steps: 500}}
  chosen: sac
  sample_size: 8
  search_max_steps: 6
  search_candidates: 5
  ladder_candidates: [3]
  ladder_phases: [2]
  map_target_points: 3
  map_separation_points: 2
