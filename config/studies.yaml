# saltpipe: the full reproduction of Valance & Berzi (J. Fluid Mech. 2022) and every study
# beyond the paper (issue 17):  snakemake --cores 2 --configfile config/studies.yaml
# config/config.yaml with its `studies` section switched on; every other section is the
# same (tests/test_config.py checks it), so the reproduction's outputs are shared.
# Every key is described, with its units and default, in config/schema.yaml.
# Units: lengths in d, velocities in sqrt(g' d), times in sqrt(d/g'), masses in m.

contact:            # Table 1, in units of the particle mass m (docs/numerics.md)
  k_n: 1.0e+7
  gamma_n: 181.8
  gamma_t: 181.8
  mu: 0.5
  friction_bound: positive   # or absolute: mu |f_n| (LAMMPS)

bed:
  variant: regular
  polydispersity: 0.1
  seed: 1
  count: 256       # spheres in the periodic row

impact_shots:       # figure 2: DEM shots on the bed, no fluid
  speed: 20
  angles: [2, 3, 4, 5, 7.5, 10, 15, 20, 30, 40, 50, 60, 70, 80, 90]
  shots_per_angle: 2000
  incoming_spin: 0        # omega r / v_x of the incoming sphere (rolling forward: -1)
  seed: 2022
  steps_per_contact: 50
  max_contact_steps: 100000
  clearance: 0.01

impact_shots_sensitivity:   # speed, bed variant and gamma_n reading
  speeds: [5, 10, 20, 50, 100, 200]
  angles: [3, 5, 10, 20, 40, 90]
  shots_per_angle: 500
  alternative_gamma_n: 257.1

spin_shots:         # shots arriving with the DC particles' spin (figure 2)
  angles: [2, 3, 5, 10, 20, 40, 90]
  shots_per_angle: 1000
  arrival_angle_max: 5

impact_shots_robustness:    # stiff and extreme cases, each at n_c and 2 n_c
  stiffness: [1.0e+5, 1.0e+6, 1.0e+7, 1.0e+8, 1.0e+9]
  angles: [0.5, 90]
  speeds: [1, 200]
  speed_angles: [5, 90]
  shots: 200

shot_convergence:   # work-precision of the impact shots: n_c study and shots-per-angle study
  steps_per_contact: [6, 12, 25, 50, 100, 200]
  reference_steps_per_contact: 800
  shots: 500
  shots_per_angle: [100, 250, 500, 1000, 2000, 4000]
  repeats: 8
  angles: [3, 10, 30, 90]

verification:       # optional: the impact shots checked against LAMMPS (needs lmp on PATH)
  lammps: false     # true: rule lammps_verification -> results/verification/lammps.nc, in the report
  shots_per_angle: 520   # (>= 500 paired: a few grazing shots do not reach the level)
  angles: [3, 10, 30, 90]
  saltpipe_steps_per_contact: 400   # saltpipe's compared run (converged); n_c above beside

rebound:
  source: fitted    # the PT stages use the impact-shot fit; "paper" pins the coefficients below
  fit_to: e_vec
  bootstrap: 200
  bootstrap_seed: 7
  paper: {a: 0.86, b: 0.1, a_y: 1.44, b_y: 0.68}

pt_analytic:        # defaults for every case
  members: 400
  spacing: cosine
  jacobian_fd_step: 1.0e-6

pt_numeric:         # defaults for every case: solve_bvp in sigma, shooting cross-check
  members: 101
  tolerance: 1.0e-6
  initial_nodes: 41
  max_nodes: 5000
  concentration_cap: 0.6    # c_max of the cap of c inside 1/(1 - c) only
  cap_alternative: 0.3
  shooting_rtol: 1.0e-11
  jacobian_fd_step: 1.0e-5
  step_check_every: 10
  cap_check_every: 10
  profile_heights: 101
  profile_hold_ups: [1.9e-4, 1.6e-3, 1.2e-2, 3.1e-2]   # figures 7 and 8

pt_convergence:     # error against cost of the numerical PT, main case
  tolerances: [1.0e-3, 1.0e-4, 1.0e-5, 1.0e-6, 1.0e-7]
  initial_nodes: [11, 41, 161]
  shooting_rtols: [1.0e-6, 1.0e-8, 1.0e-12]   # the smallest is the reference

pt_extremes:        # numerical PT near threshold and far above it
  St: [10, 100, 1000]
  shields_factors: [1.2, 2, 10]
  near_threshold: 1.001

trajectory:         # figure 12
  St: 100
  rebound_vy: 100
  samples: 401

critical_shields:   # figure 13
  St_min: 10
  St_max: 1000
  count: 200
  curves_St: [20, 30, 40, 50, 60, 100]
  curves_rebound_vy_min: 0.5
  curves_rebound_vy_max: 200
  curves_samples: 400

dc:                 # DC simulations (paper 2.3); every key is in config/schema.yaml
  seed: 11
  domain_length: 5120
  polydispersity: 0.1
  fluid_origin: top
  bin_height: 0.5
  grid_height: 2000
  fluid_interval: 0.25     # (0.5: the momentum balance off by 2-4 % at the largest M)
  fluid_averaging_time: 0       # no moving average (see the schema)
  flight_step: 0.5
  steps_per_contact: 50
  mode: multirate
  coupling: two_way
  fluid_torque: none      # or stokes: spin relaxes to half the vorticity (eq. 2.13 has none)
  fluid_solve: full       # or sparse: empty bins in closed form (the same to round-off)
  freeze_speed: 0.01
  family_split_height: 15
  transient_min: 200
  steady_window: 200
  steady_tolerance: 0.05
  averaging_time: 2000
  max_time: 6000
  block_time: 100
  checkpoint_interval: 1000

dc_convergence:     # DC error against cost (report): main case, one hold-up, reduced domain
  hold_up: 1.2e-2
  domain_length: 1024
  averaging_time: 1000
  max_time: 3000
  seeds: 4
  seed: 101
  knobs:            # the last value of each list is its reference
    steps_per_contact: [12, 25, 50, 100]
    flight_step: [0.5, 0.2, 0.1, 0.05]
    fluid_interval: [2, 1, 0.5, 0.25, 0.125]
    fluid_averaging_time: [2, 1, 0.5, 0]
    averaging_time: [250, 500, 1000, 2000]
    domain_length: [256, 512, 1024, 2048, 5120]
    seeds: [1, 2, 4, 8]

dc_extremes:        # DC in stiff and extreme cases (report), reduced domain
  domain_length: 512
  averaging_time: 500
  max_time: 1500
  seed: 201
  runs:
    - {label: M at the PT fold, St: 100, Sh: 0.05, hold_up: 0.068}
    - {label: twice the PT fold (deposition), St: 100, Sh: 0.05, hold_up: 0.14}
    - {label: Sh = 1.13 Sh_c (near the threshold), St: 100, Sh: 0.02, hold_up: 1.0e-3}
    - {label: stiff contacts (k_n = 1e9), St: 100, Sh: 0.05, hold_up: 1.2e-2, k_n: 1.0e+9}
    - {label: soft contacts (k_n = 1e5), St: 100, Sh: 0.05, hold_up: 1.2e-2, k_n: 1.0e+5}

studies:            # beyond the paper's model (results/studies/); every key is in config/schema.yaml
  # each re-runs the main case's DC grid (hold_ups: its part; empty: all) with one dc key
  # switched, beside the grid's own runs
  fluid_torque: {run: true, hold_ups: []}   # dc.fluid_torque = stokes
  random_bed: {run: true, hold_ups: [1.2e-2, 3.1e-2]}   # dc.bed_variant = random, law kept
  collisions: {run: true, hold_ups: [], grid_height: 20000, fluid_solve: sparse}    # dc.collisions = binary
  threshold:                # the onset of deposition by bisection in M
    run: true
    bracket: [0.031, 0.05]  # the grid's last run without and first with deposition
    tolerance: 0.02         # relative half-width of the final bracket
    seeds: 3
    max_seeds: 9
    max_steps: 8
  law_uncertainty:          # the fitted law's bootstrap samples through the main case's PT
    samples: 32             # the first 32 of rebound.bootstrap (~3 s of CPU each)

figures:
  dpi: 300
  main_case: {St: 100, Sh: 0.05}          # figures 3-8
  fig14_cases: [{St: 100, Sh: 0.075}, {St: 100, Sh: 0.05}, {St: 60, Sh: 0.05}]
  with_dc: true
  pdf_hold_up: 1.2e-2                     # figures 9-11

cases:              # (St, Sh) of the paper's figures 3-11 and 14, with their DC hold-ups
  - St: 100
    Sh: 0.05
    dc:   # 12 values ~evenly spaced in log M from 1.9e-4 to 3.1e-2, then 4e-2 and 5e-2
      # (saturation of Q and the onset of deposition)
      hold_ups: [1.9e-4, 2.9e-4, 4.5e-4, 6.8e-4, 1.0e-3, 1.6e-3, 2.6e-3, 4.4e-3, 7.3e-3,
                 1.2e-2, 1.9e-2, 3.1e-2, 4.0e-2, 5.0e-2]
  - St: 100
    Sh: 0.075
    dc:   # across the stable PT branch (M_max = 0.13 with the fitted law)
      hold_ups: [2.0e-4, 4.9e-4, 1.2e-3, 2.9e-3, 7.0e-3, 1.7e-2, 4.1e-2, 1.0e-1]
  - St: 60
    Sh: 0.05
    dc:   # across the stable PT branch (M_max = 3.5e-3 with the fitted law)
      hold_ups: [1.9e-4, 2.8e-4, 4.2e-4, 6.2e-4, 9.2e-4, 1.4e-3, 2.0e-3, 3.0e-3]
