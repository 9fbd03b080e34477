# saltpipe: the reduced configuration for CI. Complete on its own (not merged over
# config.yaml): every stage and every figure, at small sizes.

contact:
  k_n: 1.0e+7
  gamma_n: 181.8
  gamma_t: 181.8
  mu: 0.5
  friction_bound: positive   # or absolute: mu |f_n| (LAMMPS)

bed:
  variant: regular
  polydispersity: 0.1
  seed: 1
  count: 64       # spheres in the periodic row

impact_shots:
  speed: 20
  angles: [2, 5, 10, 20, 40, 90]
  shots_per_angle: 200
  incoming_spin: 0        # omega r / v_x of the incoming sphere (rolling forward: -1)
  seed: 2022
  steps_per_contact: 50
  max_contact_steps: 100000
  clearance: 0.01

impact_shots_sensitivity:   # speed, bed variant and gamma_n reading
  speeds: [5, 50, 200]
  angles: [3, 5, 10, 20, 40, 90]
  shots_per_angle: 50
  alternative_gamma_n: 257.1

spin_shots:         # shots arriving with the DC particles' spin (figure 2)
  angles: [2, 3, 5, 10, 20, 40, 90]
  shots_per_angle: 200
  arrival_angle_max: 5

impact_shots_robustness:    # stiff and extreme cases, each at n_c and 2 n_c
  stiffness: [1.0e+5, 1.0e+6, 1.0e+7, 1.0e+8, 1.0e+9]
  angles: [0.5, 90]
  speeds: [1, 200]
  speed_angles: [5, 90]
  shots: 20

shot_convergence:   # work-precision of the impact shots, tiny
  steps_per_contact: [6, 12, 25, 50, 100]
  reference_steps_per_contact: 400
  shots: 50
  shots_per_angle: [25, 50, 100, 200]
  repeats: 3
  angles: [3, 30, 90]

verification:       # optional: the impact shots checked against LAMMPS (needs lmp on PATH)
  lammps: false     # true: rule lammps_verification -> results/verification/lammps.nc, in the report
  shots_per_angle: 520   # (>= 500 paired: a few grazing shots do not reach the level)
  angles: [3, 10, 30, 90]
  saltpipe_steps_per_contact: 400   # saltpipe's compared run (converged); n_c above beside

rebound:
  source: fitted
  fit_to: e_vec
  bootstrap: 20
  bootstrap_seed: 7
  paper: {a: 0.86, b: 0.1, a_y: 1.44, b_y: 0.68}

pt_analytic:
  members: 41
  spacing: cosine
  jacobian_fd_step: 1.0e-6

pt_numeric:
  members: 15
  tolerance: 1.0e-6
  initial_nodes: 41
  max_nodes: 5000
  concentration_cap: 0.6
  cap_alternative: 0.3
  shooting_rtol: 1.0e-11
  jacobian_fd_step: 1.0e-5
  step_check_every: 7
  cap_check_every: 7
  profile_heights: 21
  profile_hold_ups: [1.9e-4, 1.2e-2]

pt_convergence:
  tolerances: [1.0e-4, 1.0e-6]
  initial_nodes: [41]
  shooting_rtols: [1.0e-8, 1.0e-11]

pt_extremes:
  St: [100]
  shields_factors: [10]
  near_threshold: 1.001

trajectory:
  St: 100
  rebound_vy: 100
  samples: 101

critical_shields:
  St_min: 10
  St_max: 1000
  count: 12
  curves_St: [20, 60, 100]
  curves_rebound_vy_min: 0.5
  curves_rebound_vy_max: 200
  curves_samples: 60

dc:                 # a short sweep: small domain, short windows
  seed: 11
  domain_length: 1024
  polydispersity: 0.1
  fluid_origin: top
  bin_height: 0.5
  grid_height: 2000
  fluid_interval: 0.5
  fluid_averaging_time: 0
  flight_step: 0.5
  steps_per_contact: 50
  mode: multirate
  coupling: two_way
  fluid_torque: none      # or stokes: spin relaxes to half the vorticity (eq. 2.13 has none)
  fluid_solve: full       # or sparse: empty bins in closed form (the same to round-off)
  freeze_speed: 0.01
  family_split_height: 15
  transient_min: 100
  steady_window: 100
  steady_tolerance: 0.05
  averaging_time: 300
  max_time: 900
  block_time: 50
  checkpoint_interval: 200

dc_convergence:     # tiny: two values per knob, two seeds
  hold_up: 1.2e-2
  domain_length: 256
  averaging_time: 200
  max_time: 600
  seeds: 2
  seed: 101
  knobs:
    steps_per_contact: [25, 50]
    flight_step: [0.5, 0.25]
    fluid_interval: [1, 0.5]
    fluid_averaging_time: [1, 0]
    averaging_time: [100, 200]
    domain_length: [128, 256]
    seeds: [1, 2]

dc_extremes:        # tiny
  domain_length: 128
  averaging_time: 100
  max_time: 300
  seed: 201
  runs:
    - {label: twice the PT fold (deposition), St: 100, Sh: 0.05, hold_up: 0.14}
    - {label: stiff contacts (k_n = 1e9), St: 100, Sh: 0.05, hold_up: 1.2e-2, k_n: 1.0e+9}

studies:            # tiny: each at one or two of the main case's hold-ups
  fluid_torque: {run: true, hold_ups: [1.6e-3, 1.2e-2]}
  random_bed: {run: true, hold_ups: [1.2e-2]}
  collisions: {run: true, hold_ups: [1.6e-3, 1.2e-2], grid_height: 20000, fluid_solve: sparse}
  threshold:        # tiny: the ci runs deposit between M = 0.031 and 0.05; at most 5 runs
    run: true
    bracket: [0.031, 0.05]
    tolerance: 0.05
    seeds: 2
    max_seeds: 3
    max_steps: 2
  law_uncertainty:  # four samples of the rebound law through the PT
    samples: 4

figures:
  dpi: 100
  main_case: {St: 100, Sh: 0.05}
  fig14_cases: [{St: 100, Sh: 0.05}, {St: 60, Sh: 0.05}]
  with_dc: true
  pdf_hold_up: 1.2e-2

dc_check: {run: false}   # (a sweep's cases get one: config/ci-sweep.yaml)

resources: {max_memory_gb: 8}   # a config whose DC run would hold more is refused

cases:
  - {St: 100, Sh: 0.05, dc: {hold_ups: [1.6e-3, 1.2e-2, 3.1e-2, 5e-2]}}
  - {St: 60, Sh: 0.05, dc: {hold_ups: [1e-3]}}
  - {St: 20, Sh: 1e-1}      # below threshold (Sh_c(20) = 0.373): an empty family, by design
