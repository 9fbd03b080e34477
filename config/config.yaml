# saltpipe: the full reproduction of Valance & Berzi (J. Fluid Mech. 2022).
# Every key is described, with its units and default, in config/schema.yaml.
# Units: lengths in d, velocities in sqrt(g' d), times in sqrt(d/g'), masses in m.

contact:            # Table 1, in units of the particle mass m (see ERRATA)
  k_n: 1.0e+7
  gamma_n: 181.8
  gamma_t: 181.8
  mu: 0.5

bed:
  variant: regular
  polydispersity: 0.1
  seed: 1

rebound:
  source: paper     # the impact-shot fit ("fitted") arrives with the DEM stage
  paper: {a: 0.86, b: 0.1, a_y: 1.44, b_y: 0.68}

pt_analytic:        # defaults for every case
  members: 400
  spacing: cosine
  jacobian_fd_step: 1.0e-6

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

figures:
  dpi: 300

cases:              # (St, Sh) of the paper's figures 3-11 and 14
  - {St: 100, Sh: 0.05}
  - {St: 100, Sh: 0.075}
  - {St: 60, Sh: 0.05}
