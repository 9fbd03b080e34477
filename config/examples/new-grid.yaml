# saltpipe: a worked example of a new (St, Sh) case with its own DC hold-up grid.
#
#   snakemake --cores 2 -n --configfile config/examples/new-grid.yaml   # what would run
#   snakemake --cores 2 --configfile config/examples/new-grid.yaml      # a few minutes
#
# A --configfile replaces config/config.yaml (it is not merged over it): every key left out
# here takes its default from config/schema.yaml, which also gives its meaning and units.
# The sizes below are small (as in config/ci.yaml) so that the whole workflow runs in
# minutes; delete a section to get the paper's sizes back.

cases:
  - St: 200          # the new case: results/pt_analytic/St200_Sh0.04.nc, ...
    Sh: 0.04         # Sh_c(200) = 0.0037: well above the transport threshold
    pt_analytic: {members: 101}          # a per-case override of the section below
    dc:
      hold_ups: [1.0e-3, 4.0e-3, 1.2e-2]   # its DC grid: results/dc/St200_Sh0.04/M0.001.nc, ...
  - St: 100          # the paper's main case, for comparison (PT only: no DC grid)
    Sh: 0.05

figures:
  dpi: 100
  main_case: {St: 200, Sh: 0.04}   # figures 3-11 show the new case
  fig14_cases: [{St: 200, Sh: 0.04}, {St: 100, Sh: 0.05}]
  with_dc: true
  pdf_hold_up: 1.2e-2              # figures 2 and 9-11 draw the main case's run nearest it

rebound:
  source: fitted     # or paper: no impact shots at all for the PT stages
  bootstrap: 20

# verification: {lammps: true}   # the impact shots checked against LAMMPS (needs lmp on PATH)

impact_shots:
  angles: [2, 5, 10, 20, 40, 90]
  shots_per_angle: 200

impact_shots_sensitivity:
  speeds: [5, 50, 200]
  shots_per_angle: 50

impact_shots_robustness:
  shots: 20

spin_shots:
  shots_per_angle: 200

bed:
  count: 64

pt_analytic:
  members: 41

pt_numeric:
  members: 15
  step_check_every: 7
  cap_check_every: 7
  profile_heights: 21
  profile_hold_ups: [1.0e-3, 1.2e-2]   # figures 7 and 8 (stable-branch members)

shot_convergence:    # the report's studies, at small sizes
  steps_per_contact: [6, 12, 25, 50, 100]
  reference_steps_per_contact: 400
  shots: 50
  shots_per_angle: [25, 50, 100, 200]
  repeats: 3
  angles: [3, 30, 90]

dc_convergence:
  domain_length: 256
  averaging_time: 200
  max_time: 600
  seeds: 2
  knobs:
    steps_per_contact: [25, 50]
    flight_step: [0.5, 0.25]
    fluid_interval: [0.5, 0.25]
    fluid_averaging_time: [1, 0]
    averaging_time: [100, 200]
    domain_length: [128, 256]
    seeds: [1, 2]

dc_extremes:
  domain_length: 128
  averaging_time: 100
  max_time: 300
  runs: []             # none: the stiff and extreme DC cases of the paper's grid are in config.yaml

pt_convergence:
  tolerances: [1.0e-4, 1.0e-6]
  initial_nodes: [41]
  shooting_rtols: [1.0e-8, 1.0e-11]

pt_extremes:
  St: [100]
  shields_factors: [10]

trajectory:
  samples: 101

critical_shields:
  count: 12
  curves_St: [20, 100, 200]
  curves_samples: 60

dc:                  # short runs on a small domain
  domain_length: 1024
  transient_min: 100
  steady_window: 100
  averaging_time: 300
  max_time: 900
  block_time: 50
  checkpoint_interval: 200
  fluid_torque: none   # the paper's model; stokes: the Stokes torque on the spin
