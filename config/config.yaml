# bubblerep: the paper's settings (Klapcsik et al., Tables 1-2 and Section 2).
# Every key is checked against workflow/schemas/config.schema.yaml and the ranges in
# src/bubblerep (params.py, experiments/*.py) before any job starts.
# Write floats with a dot (1.0e-10): YAML reads 1e-10 as a string.

run_name: paper                  # outputs go to results/paper/, figures/paper/, logs/paper/

liquid:                          # water (paper, Section 2)
  density_kg_m3: 998.0           # rho_L
  sound_speed_m_s: 1500.0        # c_L; also sets lambda0 = c/f0 = 6 cm
  surface_tension_n_m: 0.0725    # sigma
  viscosity_pa_s: 0.001          # mu_L
  ambient_pressure_bar: 1.0      # P0 = P_inf
  vapour_pressure_bar: 0.0       # p_v: not in the paper, kept as a parameter

bubble:
  equilibrium_radius_um: 60.0    # R0
  polytropic_exponent: 1.4       # n (adiabatic air)

drive:                           # the two standing waves; node of both at x = 0
  f0_khz: 25.0                   # low-frequency component (antinode at x/lambda0 = 0.25)
  f1_khz: 50.0                   # high-frequency component (antinodes at 0.125, 0.375)
                                 # (the amplitudes PA0, PA1 are the agent's action, not config)

model:                           # choices where the paper is silent (docs/model.md)
  convective_pressure_derivative: false  # add x' dp/dx to d/dt p in Keller-Miksis (< 1e-6 lambda0 / 50 cycles)
  liquid_velocity_in_drag: true          # Levich drag on x' - v_ex, v_ex the acoustic liquid velocity

solver:                          # adaptive Runge-Kutta; times in acoustic cycles of f0
  method: dop853                 # Dormand-Prince 8(5,3): the paper's physics to 1e-9 lambda0 on regular
                                 # trajectories in 1.1-1.4x less time per stage (docs/solvers.md "The model and the
                                 # solver"); rkck45: Cash-Karp 4(5), the paper's GPU direct search's pair
  atol: 1.0e-10                  # absolute tolerance (paper)
  rtol: 1.0e-10                  # relative tolerance (paper)
  h_init_cycles: 1.0e-4          # first step of a run
  h_min_cycles: 1.0e-13          # a rejected step below this ends the run: STEP_UNDERFLOW
  h_max_cycles: 0.05             # largest step
  max_steps: 50000000            # steps (accepted + rejected) per trajectory: else MAX_STEPS

linear_theory:                   # Fig. 1
  x_max_over_lambda: 0.3         # plotted range [0, x_max] of x/lambda0
  points: 601                    # grid points
  pa0_bar: 0.2                   # amplitudes at which the linear drift (arrows, lower panel) is evaluated
  pa1_bar: 0.2
  observation_window_over_lambda: [0.05, 0.25]  # the control window [x_min, x_max] (paper, Table 2)
  # the drift check (rule linear_drift; the linear-feedback controller's amplitude limits rest on it): each
  # component alone at each amplitude, from rest at each start; the simulated drift over cycles 50-100
  # against the linear drift at the bubble's mean position over them
  drift_x0_over_lambda: [0.07, 0.1, 0.15, 0.2, 0.23]
  drift_pa0_bar: [0.1, 0.2, 0.3]
  drift_pa1_bar: [0.05, 0.1, 0.15]
  drift_settle_cycles: 50
  drift_measure_cycles: 50

bifurcation:                     # Fig. 2: mean position over PA0 at fixed PA1
  pa1_bar: [0.1]                 # one diagram (and NetCDF file) per value; the paper shows 0.1 bar
  pa0_start_bar: 0.1             # PA0 grid: 151 steps from 0.1 to 0.6 bar (paper)
  pa0_stop_bar: 0.6
  pa0_steps: 151
  # 5 initial positions "in the range (0.05, 0.2)": the paper does not list them; we take
  # the 5 evenly spaced interior points of that open interval
  x0_over_lambda: [0.075, 0.1, 0.125, 0.15, 0.175]
  transient_cycles: 8192         # discarded (paper)
  recorded_cycles: 256           # recorded: per-cycle mean position of each (paper)

figures:
  dpi: 200                       # PNG resolution; every figure is also written as PDF
  ema_alpha: 0.02                # learning curves (Figs. 3-4): EMA over episodes, y = a x + (1 - a) y
  fig4_best_by: return           # Fig. 4's "three best models": the highest final EMA return, the paper's
                                 # yardstick (with the terminal reward it counts arrivals); or: success

env:                             # the control problem (paper Section 3, Table 2)
  step_cycles: 50                # acoustic cycles per action (amplitudes held constant)
  max_episode_steps: 12          # actions per episode, then truncation
  x_min_over_lambda: 0.05        # observation limits x_min, x_max (also the random start/target range)
  x_max_over_lambda: 0.25
  pa_min_bar: 0.0                # action limits P_A,min, P_A,max for both components
  pa_max_bar: 1.0
  reward_exponent: 0.2           # k in r = 1 - (d/d_max)^k
  success_tolerance_over_lambda: 0.01  # |x - x_T| below this terminates the episode (success)
  success_reward: 100.0          # added on the step that reaches the target; with failure_penalty -100 the
  failure_penalty: -100.0        # reward of a step whose simulation failed: the authors' code's terminal
                                 # reward (docs/control.md; not in the paper, whose shaped reward alone
                                 # is success_reward 0, failure_penalty -1 here)
  window_exit: clip              # bubble outside [x_min, x_max]: clip (observe the edge, go on) or terminate
  observation_scale: 4.0         # observation = 4 x/lambda0 (paper: normalised by x_max)
  threads: 1                     # numba threads of the batched environment

agent:                           # DDPG: paper Table 1 (docs/learning.md)
  learning_rate: 2.5e-4          # Adam, actor and critic
  fused_adam: true               # torch's fused Adam kernel: 1.10x per update (docs/learning.md); other rounding
  gamma: 0.99                    # discount factor
  batch_size: 256
  buffer_size: 10000
  tau: 5.0e-3                    # soft target update weight
  exploration_noise: 0.1         # Gaussian std...
  noise_space: normalized        # ...in the [-1, 1] tanh space (0.05 bar here), as CleanRL; 'action': in bar
  success_end: absorbing         # a reached target ends the episode, nothing after it (with env.success_reward,
                                 # the authors' MDP); without the bonus, absorbing collapses onto zero
                                 # amplitudes and 'bootstrap' (as through a truncation) is what learns
  policy_delay: 2                # critic updates per actor/target update (CleanRL's DDPG; not in the paper)
  hidden_layers: [256, 256]      # the paper's case-study network (256-256-Tanh)
  activation: tanh               # relu or tanh in the hidden layers

training:
  total_env_steps: 60000         # environment steps (all environments together); not given in the paper:
                                 # the recipe's curves still rise at 30k (docs/learning.md)
  num_envs: 1                    # environments stepped together in one batched call
  seed: 1                        # seeds Python, NumPy, torch, the environments and the action space
  device: auto                   # auto (CUDA if available), cpu or cuda
  torch_threads: 1               # fixed: the thread count changes float results
  learning_starts: 1000          # uniform random actions before learning (not given in the paper)
  updates_per_env_step: 1        # gradient updates per environment step
  checkpoint_every_env_steps: 5000  # a killed job resumes from here (0: only at the end)
  eval_every_env_steps: 2500     # deterministic policy on the eval grid this often (0: never)
  eval_grid_points: 7            # eval grid: 7 x0 times 7 x_T over the window
  eval_max_steps: 15             # actions per evaluation episode
  policy_selection: best         # exported policy: best on the eval grid (or last)

sweep:                           # Figs. 3-4 (paper Section 3.1): Table 1 fixed, the network varied
  seeds: [1]                     # one seed per run, as the paper
  runs:                          # each: overrides of agent / training keys (and its own seeds)
    relu_64_64:       {agent: {hidden_layers: [64, 64], activation: relu}}
    relu_128_128:     {agent: {hidden_layers: [128, 128], activation: relu}}
    relu_256_256:     {agent: {hidden_layers: [256, 256], activation: relu}}
    relu_128_128_128: {agent: {hidden_layers: [128, 128, 128], activation: relu}}
    relu_256_256_256: {agent: {hidden_layers: [256, 256, 256], activation: relu}}
    relu_128:         {agent: {hidden_layers: [128], activation: relu}}
    tanh_128_128:     {agent: {hidden_layers: [128, 128], activation: tanh}}
    tanh_256_256:                # the case-study network; two seeds, since one seed in three of the recipe is
      agent: {hidden_layers: [256, 256], activation: tanh}  # slow (docs/results/paper-run.md): both slow 1 in 9
      seeds: [1, 2]
  case_study: tanh_256_256       # the run whose policy Figs. 5-7 use (its seed: best evaluation during training)
  case_study_policy: trained     # trained: the sweep's; committed: models/case_study_policy.pt (no training)

sweep_statistics:                # the sweep's findings on many seeds (docs "Sweep on many seeds"): snakemake sweep_statistics
  seeds: [1, 2, 3, 4, 5]         # every sweep network on each seed (the sweep's seed 1, and the case study's 2, are the same jobs)
  confidence: 0.95               # every interval: percentile bootstrap over seeds (stratified for P(X > Y))
  bootstrap_resamples: 10000
  bootstrap_seed: 0              # with the name of what is resampled: every number exactly reproducible
  curve_points: 241              # global steps at which the banded Figs. 3-4 are evaluated
  runs_from: trained             # trained: the training jobs (run where missing); committed: docs/sweep/seeds

evaluation:                      # Figs. 5-6 (paper Section 4): the controllers on the map and the case study
  map_points: 101                # the map: 101 x0 times 101 x_T over the window (paper)
  max_steps: 20                  # actions per map episode: training used 12; 20 shows the paper's "< 15 steps"
  push_pa_start_bar: 0.05        # constant push, the paper's "naive approach": the amplitudes scanned on
  push_pa_stop_bar: 1.0          # the case study; it arrives only for about 0.135-0.145 bar (docs/results/evaluation.md),
  push_pa_steps: 96              # hence the 0.01-bar grid; the map uses the fastest
  push_max_steps: 400            # give up after 20 000 cycles
  linear_pa_max_bar: [0.2, 0.1]  # linear feedback: [PA0, PA1] where linear theory holds within 15 % (docs/results/evaluation.md)
  search_candidates: 11          # direct search: 11 x 11 candidate pairs simulated per decision
  search_map_points: 11          # ... on its own 11 x 11 map (121 one-step simulations per decision)
  case_x0_over_lambda: 0.05      # the case study (Fig. 6): 0.05 -> 0.25
  case_x_target_over_lambda: 0.25
  case_max_steps: 400            # steps allowed to each controller on it (the constant push needs 367)
  case_points_at_steps: [1, 2, 3, -1]  # Fig. 7's points 1-4: starts of the first three steps and of the last

constant_push:                   # the paper's naive approach, two readings (docs/results/evaluation.md); the push scan runs both
  rule: single_component         # the map's and the case study's constant push: this component alone (the paper's
  component: f0                  # reading; f0: 25 kHz, antinode at the case study's target 0.25); faster_component:
                                 # each step the component whose linear drift points toward the target

velocity_map:                    # Fig. 7: one step at every (PA0, PA1) from each case-study point
  pa0_points: 256                # paper: 256 x 256 over [0, 1] bar
  pa1_points: 256
  pa_max_bar: 1.0
  backend: auto                  # cuda where a CUDA GPU is present, else the parallel CPU driver
  neighbourhood_bar: 0.05        # robustness: mean velocity within +-0.05 bar of the agent's action / the optimum

ablation:                        # the learning study (docs/learning.md): snakemake learning_ablation
  seeds: [1]                     # one seed per single change; three where it matters (below)
  eval_grid_points: 21           # final score: the exported policy from 21 x 21 (x0, x_T) pairs...
  eval_max_steps: 15             # ...at most 15 actions each (the paper's "less than 15 steps")
  runs:                          # each: overrides of env / agent / training keys (and its own seeds)
    table1:                      # the paper's Table 1 as we read it
      env: &shaped {success_reward: 0.0, failure_penalty: -1.0}  # the shaped reward alone, as first run
      agent: {exploration_noise: 0.1, success_end: absorbing, gamma: 0.99}
      training: {total_env_steps: 30000}
      seeds: [1, 2, 3]
    noise:                       # exploration 1.0 in the tanh space = 0.5 bar
      env: *shaped
      agent: {exploration_noise: 1.0, success_end: absorbing, gamma: 0.99}
      training: {total_env_steps: 30000}
    bootstrap:                   # a reached target bootstraps like a truncation
      env: *shaped
      agent: {exploration_noise: 0.1, success_end: bootstrap, gamma: 0.99}
      training: {total_env_steps: 30000}
      seeds: [1, 2, 3]
    bootstrap_60k:               # the first recipe: the bootstrap end, twice the budget (its first 30k steps are the 30k run's)
      env: *shaped
      agent: {exploration_noise: 0.1, success_end: bootstrap, gamma: 0.99}
      training: {total_env_steps: 60000}
      seeds: [1, 2, 3]
    bootstrap_gamma09:           # the bootstrap end with a horizon of ~10 steps
      env: *shaped
      agent: {exploration_noise: 0.1, success_end: bootstrap, gamma: 0.9}
      training: {total_env_steps: 30000}
      seeds: [1, 2]
    noise_bootstrap:             # both
      env: *shaped
      agent: {exploration_noise: 1.0, success_end: bootstrap, gamma: 0.99}
      training: {total_env_steps: 30000}
      seeds: [1, 2, 3]
    noise_bootstrap_gamma09:     # both, and a horizon of ~10 steps instead of ~100 (gamma 0.99)
      env: *shaped
      agent: {exploration_noise: 1.0, success_end: bootstrap, gamma: 0.9}
      training: {total_env_steps: 30000}
      seeds: [1, 2, 3]
    noise_hold:                  # a reached target is worth holding its reward forever: r / (1 - gamma)
      env: *shaped
      agent: {exploration_noise: 1.0, success_end: hold, gamma: 0.99}
      training: {total_env_steps: 30000}
    noise_bootstrap_gamma09_90k: # the same, three times the budget: where does the curve flatten?
      env: *shaped
      agent: {exploration_noise: 1.0, success_end: bootstrap, gamma: 0.9}
      training: {total_env_steps: 90000}
      seeds: [1, 2]
    bonus_60k:                   # the recipe: the authors' code's terminal reward (docs/control.md): +100
      env: {success_reward: 100.0, failure_penalty: -100.0}   # on arrival, -100 on a failed simulation, absorbing
      agent: {exploration_noise: 0.1, success_end: absorbing, gamma: 0.99}
      training: {total_env_steps: 60000}
      seeds: [1, 2, 3]
    bonus:                       # the same at 30k steps (its steps are the first half of bonus_60k's)
      env: {success_reward: 100.0, failure_penalty: -100.0}
      agent: {exploration_noise: 0.1, success_end: absorbing, gamma: 0.99}
      training: {total_env_steps: 30000}
      seeds: [1, 2, 3]
    bonus_16env:                 # closer to the authors' layout: 16 environments per vector step, 16 updates
      env: {success_reward: 100.0, failure_penalty: -100.0}   # per vector step, one per environment step
      agent: {exploration_noise: 0.1, success_end: absorbing, gamma: 0.99}
      training: {total_env_steps: 60000, num_envs: 16}        # (one seed: what the 2 cores allowed)
    noise_bootstrap_td3:         # diagnostic: is the failure DDPG's?
      env: *shaped
      agent: {exploration_noise: 1.0, success_end: bootstrap, algorithm: td3, gamma: 0.99}
      training: {total_env_steps: 30000}

robustness:                      # robust and universal control (docs "Robustness", "Universal control"): in all
  runs:                          # each: overrides of the recipe (the sweep's case-study run)
    robust:                      # the journal version's domain randomisation
      randomization: {radius_relative_spread: 0.05, amplitude_error: 0.1, position_noise_over_lambda: 0.002}
    universal:                   # the paper's outlook: the bubble's size in the observation, R0 over 54-66 um
      env: {observe_radius: true}
      randomization: {radius_relative_spread: 0.1, amplitude_error: 0.1, position_noise_over_lambda: 0.002}
      training: {total_env_steps: 120000, eval_radii_um: [54.0, 60.0, 66.0]}  # twice the recipe's budget
      seeds: [1, 2]
    # the universal study's screening variants (docs "Universal control", The study): 60 000 steps, 2 seeds each
    universal_centred:           # R0 observed as (R0 - 60 um) / 6 um: -1 to 1 over 54-66 um, the positions' spread
      env: {observe_radius: true, radius_observation_center_um: 60.0, radius_observation_um: 6.0}
      randomization: {radius_relative_spread: 0.1, amplitude_error: 0.1, position_noise_over_lambda: 0.002}
      training: {total_env_steps: 60000, eval_radii_um: [54.0, 60.0, 66.0]}
      seeds: [1, 2]
    universal_relu3:             # the five-seed study's best network, 256-256-256 ReLU
      env: {observe_radius: true}
      agent: {hidden_layers: [256, 256, 256], activation: relu}
      randomization: {radius_relative_spread: 0.1, amplitude_error: 0.1, position_noise_over_lambda: 0.002}
      training: {total_env_steps: 60000, eval_radii_um: [54.0, 60.0, 66.0]}
      seeds: [1, 2]
    universal_relu3_centred:     # both
      env: {observe_radius: true, radius_observation_center_um: 60.0, radius_observation_um: 6.0}
      agent: {hidden_layers: [256, 256, 256], activation: relu}
      randomization: {radius_relative_spread: 0.1, amplitude_error: 0.1, position_noise_over_lambda: 0.002}
      training: {total_env_steps: 60000, eval_radii_um: [54.0, 60.0, 66.0]}
      seeds: [1, 2]
    # the study's full budget: the variant the plan's rule picked (81.2 % over the three sizes at the screening
    # budget, the recipe 63.5 %), 120 000 steps on 4 seeds; its first 60 000 steps are the screening run's
    universal_relu3_centred_120k:
      env: {observe_radius: true, radius_observation_center_um: 60.0, radius_observation_um: 6.0}
      agent: {hidden_layers: [256, 256, 256], activation: relu}
      randomization: {radius_relative_spread: 0.1, amplitude_error: 0.1, position_noise_over_lambda: 0.002}
      training: {total_env_steps: 120000, eval_radii_um: [54.0, 60.0, 66.0]}
      seeds: [1, 2, 3, 4]
  universal_run: universal_relu3_centred_120k  # the study's pick (docs "Universal control"); shipped: its seed 2
  robust_policy: trained         # trained: the robust run's best-evaluated seed; committed: models/robust_policy.pt
  universal_policy: committed    # trained: the universal run's best-evaluated seed; committed: models/universal_policy.pt
  search_radii_um: [54.0, 57.0, 60.0, 63.0, 66.0]  # the direct search's map at each R0, every policy on its cells
  wide_radii_um: [45.0, 50.0, 70.0, 75.0, 80.0]    # ... the universal policy and the direct search only (snakemake universal)
  search_max_steps: 15           # the policies' grid's step limit

two_bubbles:                     # two coupled bubbles (docs/reference/two-bubble-environment.md); window, step, reward: env
  radii_um: [60.0, 80.0]         # either side of the 50 kHz resonance (66 um): the waves act on them differently
  coupled: true                  # radiated pressure and secondary Bjerknes force (false: side by side)
  separation_min_over_lambda: 0.01  # start and target pairs at least 0.6 mm apart...
  separation_max_over_lambda: 0.05  # ...and at most 3 mm: inside the coupling's range (0.08 lambda0)
  targets: uniform               # drawn as the starts, in their order (reachable: where random steps take the pair)
  window_exit: clip              # terminate measured worse for the search (part 1: 14 of 25, clip 16): an excursion comes back
  pair_reward: worst             # the worse bubble's: the mean's search ended one bubble home, the other stuck (docs/model.md)
  success_tolerance_over_lambda: 0.0125  # 0.75 mm: the worst-reward search's misses ended 0.010-0.013 from home
  phase_control: true            # the 50 kHz phase a third action: without it the search is stuck on a third (docs)

two_bubbles_study:               # snakemake two_bubbles (not in all): the sample, the search, the trained runs
  seeds: [1, 2, 3]
  runs:                          # the agents study's pick (docs/results/agents.md), the recipe's network and budget
    sac: {agent: {algorithm: sac}}
    sac_120k:                    # the budget check: seed 2 continued from its 60 000-step end (its checkpoint)
      agent: {algorithm: sac}
      training: {total_env_steps: 120000}
      seeds: [2]
  chosen: sac                    # the run whose best-evaluated seed plays the sample
  policy: committed              # trained: that seed; committed: models/two_bubble_policy.pt
  search_max_steps: 10           # the pilot's successes took at most 6; a search stuck stays stuck
  ladder_candidates: [3, 5, 7]   # coarser searches on the sample (18, 50, 196 simulations a decision against 484):
  ladder_phases: [2, 2, 4]       # the cheapest that matches the policy's success is the one the claims row costs
  search: committed              # played: the search replayed here (core-hours); committed: docs/two_bubbles/

agents:                          # which agent controls best (docs/results/agents.md): snakemake agents (not in all)
  seeds: [1, 2]                  # the screening: two seeds per variant (the recipe: the five-seed study's runs)
  eval_grid_points: 21           # the goals' grid (snakemake agents_goals): 21 x 21 pairs...
  eval_max_steps: 15             # ...at most 15 actions each
  runs:                          # each variant one change from the recipe (agent, training above)
    td3:         {agent: {algorithm: td3}}                                  # twin critics, smoothing, delay
    gamma095:    {agent: {gamma: 0.95}}                                     # arriving sooner is worth more
    relu3:       {agent: {hidden_layers: [256, 256, 256], activation: relu}}  # the five-seed study's best learner
    envs16:      {training: {num_envs: 16}}                                 # the authors' layout
    budget_120k: {training: {total_env_steps: 120000}}                      # short of data, or of method?
    demos:       {training: {demonstrations: direct_search}}  # the buffer starts with the search's 256 episodes
    # Stable-Baselines3 (the sb3 extra): the recipe's network, learning rate, gamma and batch
    ppo:         {agent: {algorithm: ppo}, training: {num_envs: 16, total_env_steps: 120000}}  # the paper's outlook
    sac:                         # entropy-regularised, stochastic actor; the pick: its five seeds
      agent: {algorithm: sac}
      seeds: [1, 2, 3, 4, 5]
    rppo:        {agent: {algorithm: recurrent_ppo}, training: {num_envs: 16, total_env_steps: 120000}}  # an LSTM
    sb3_ddpg:                    # the cross-check: SB3's TD3 as the recipe's DDPG (one critic, no smoothing, delay 2)
      agent: {algorithm: sb3_td3}
      seeds: [1, 2, 3]
  cross_check: sb3_ddpg          # not a candidate: P(it > recipe) is P(SB3 > in-house), its interval should hold 0.5
  chosen: sac                    # the plan's pick (docs/results/agents.md); snakemake agents_goals, agents_beside
