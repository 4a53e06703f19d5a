# bubblerep: the paper's settings (Klapcsik et al., Tables 1-2 and Section 2).
# Every key is checked against workflow/schemas/config.schema.yaml and the ranges in
# src/bubblerep (params.py, experiments/*.py) before any job starts.
# Write floats with a dot (1.0e-10): YAML reads 1e-10 as a string.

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
  pa0_bar: 0.0                   # default amplitudes of a single run (the agent sets them)
  pa1_bar: 0.0

model:                           # choices where the paper is silent (shared/design/MODEL.md)
  convective_pressure_derivative: false  # add x' dp/dx to d/dt p in Keller-Miksis (< 1e-6 lambda0 / 50 cycles)
  liquid_velocity_in_drag: true          # Levich drag on x' - v_ex, v_ex the acoustic liquid velocity

solver:                          # adaptive RKCK45; times in acoustic cycles of f0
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
  progress_chunk_cycles: 256     # progress-bar granularity (no effect on results)

figures:
  dpi: 200                       # PNG resolution; every figure is also written as PDF
