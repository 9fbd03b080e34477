# JSON schema of saltpipe's configuration (draft 2020-12, written in YAML).
# Every entry gives its type, range, default and units (in the description).
# The Snakefile and saltpipe.config both validate with this file; defaults are filled in.
# Units: lengths in d, velocities in sqrt(g' d), times in sqrt(d/g'), masses in m
# (the particle mass), with g' the reduced gravity.
$schema: "https://json-schema.org/draft/2020-12/schema"
title: saltpipe configuration
type: object
additionalProperties: false
properties:
  contact:
    description: Contact model of the DEM (paper Table 1), in units of m, d and g'.
    type: object
    additionalProperties: false
    default: {}
    properties:
      k_n:
        description: "normal spring stiffness k_n; at most 1e12 (the contact step is t_c / n_c with t_c ~ pi / sqrt(k_n): 1e12 already needs 300 times the steps of Table 1's 1e7) [m g'/d]"
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e+12
        default: 1.0e+7
      gamma_n:
        description: normal damping coefficient gamma_n [m sqrt(g'/d)]; 181.8 is Table 1, 257.1 gives e_n = 0.88 against the bed (docs/numerics.md)
        type: number
        minimum: 0
        default: 181.8
      gamma_t:
        description: tangential damping coefficient gamma_t [m sqrt(g'/d)]
        type: number
        minimum: 0
        default: 181.8
      mu:
        description: Coulomb friction coefficient mu [1]
        type: number
        minimum: 0
        default: 0.5
      friction_bound:
        description: bound of the tangential force, positive = mu max(f_n, 0) (no friction while the dashpot pulls; the default) or absolute = mu |f_n| (LAMMPS's gran/hooke, for the cross-check) [-]
        enum: [positive, absolute]
        default: positive
  bed:
    description: The rigid bumpy bed, a periodic row of immobile spheres in close contact.
    type: object
    additionalProperties: false
    default: {}
    properties:
      variant:
        description: regular (equal diameters) or random (sizes drawn uniformly within +-polydispersity) [-]
        enum: [regular, random]
        default: regular
      polydispersity:
        description: half-width of the relative size distribution of the random bed [1]
        type: number
        minimum: 0
        maximum: 0.5
        default: 0.1
      seed:
        description: seed of the random bed [-]
        type: integer
        minimum: 0
        default: 1
      count:
        description: number of bed spheres in the periodic row of the impact shots [-]
        type: integer
        minimum: 3
        maximum: 1000000
        default: 256
  rebound:
    description: Where the PT stages take the rebound law e = a - b sin(theta), e_y = a_y/sqrt(sin(theta)) - b_y from.
    type: object
    additionalProperties: false
    default: {}
    properties:
      source:
        description: "paper: the pinned coefficients below; fitted: the impact-shot fit (results/rebound/law.nc)"
        enum: [paper, fitted]
        default: fitted
      fit_to:
        description: "definition of e that a and b fit: e_vec = |<v_out>|/|v_in| (the mean rebound, as the PT model uses it) or e = <|v_out|>/|v_in|"
        enum: [e_vec, e]
        default: e_vec
      bootstrap:
        description: bootstrap resamples for the errors of the fitted coefficients [-]
        type: integer
        minimum: 2
        maximum: 100000
        default: 200
      bootstrap_seed:
        description: seed of the bootstrap resampling [-]
        type: integer
        minimum: 0
        default: 7
      paper:
        description: The paper's fitted coefficients (§3) [1]; a - b must equal a_y - b_y.
        type: object
        additionalProperties: false
        default: {}
        properties:
          a: {description: "a [1]", type: number, default: 0.86}
          b: {description: "b [1]", type: number, default: 0.1}
          a_y: {description: "a_y [1]", type: number, exclusiveMinimum: 0, default: 1.44}
          b_y: {description: "b_y [1]", type: number, default: 0.68}
  impact_shots:
    description: The impact-shot experiment (DEM, no fluid) that measures e(theta), e_y(theta).
    type: object
    additionalProperties: false
    default: {}
    properties:
      speed:
        description: "shot speed |v_in|; at most 1000 (the overlap at impact, about v sqrt(m / k_n), must stay well below d: 0.3 d at 1000 with k_n = 1e7) [sqrt(g'd)]"
        type: number
        exclusiveMinimum: 0
        maximum: 1000
        default: 20
      angles:
        description: impact angles theta of the shots [degree], in (0, 90], each once
        type: array
        minItems: 2
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0, maximum: 90}
        default: [2, 3, 4, 5, 7.5, 10, 15, 20, 30, 40, 50, 60, 70, 80, 90]
      shots_per_angle:
        description: shots at each angle, under a uniform incoming flux (the incoming line crosses a level above the bed's reach at an abscissa drawn uniformly) [-]
        type: integer
        minimum: 2
        maximum: 10000000
        default: 2000
      incoming_spin:
        description: spin of the incoming sphere as omega r / v_x, counter-clockwise positive (rolling forward is -1); 0 is a shot without spin [1]
        type: number
        minimum: -10
        maximum: 10
        default: 0
      seed:
        description: seed of the intercepts and lead times [-]
        type: integer
        minimum: 0
        default: 2022
      steps_per_contact:
        description: n_c, time steps per normal contact time t_c against an immobile sphere (dt = t_c / n_c) [-]
        type: integer
        minimum: 4
        maximum: 100000
        default: 50
      max_contact_steps:
        description: a shot still in contact after this many steps ends with status contact_step_limit [-]
        type: integer
        minimum: 100
        maximum: 1000000000
        default: 100000
      clearance:
        description: height above the bed's reach of the level whose crossings are drawn uniformly [d]
        type: number
        exclusiveMinimum: 0
        default: 0.01
  impact_shots_sensitivity:
    description: Sensitivity of the restitution to the shot speed, the bed variant and the reading of gamma_n (results/rebound/sensitivity.nc).
    type: object
    additionalProperties: false
    default: {}
    properties:
      speeds:
        description: shot speeds of the sweep, each at most 1000 (as impact_shots.speed) [sqrt(g'd)]
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0, maximum: 1000}
        default: [5, 10, 20, 50, 100, 200]
      angles:
        description: impact angles of the sweep and of the scenario comparison [degree]
        type: array
        minItems: 2
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0, maximum: 90}
        default: [3, 5, 10, 20, 40, 90]
      shots_per_angle: {description: "shots at each (speed or scenario, angle) [-]", type: integer, minimum: 2, maximum: 10000000, default: 500}
      alternative_gamma_n: {description: "the other reading of gamma_n (docs/numerics.md: 257.1 gives e_n = 0.88 against the bed) [m sqrt(g'/d)]", type: number, minimum: 0, default: 257.1}
  spin_shots:
    description: Impact shots that arrive with the spin of the DC particles, taken from the DC run at figures.pdf_hold_up (results/rebound/spin_shots.nc, figure 2).
    type: object
    additionalProperties: false
    default: {}
    properties:
      angles:
        description: impact angles of the spin shots [degree]
        type: array
        minItems: 2
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0, maximum: 90}
        default: [2, 3, 5, 10, 20, 40, 90]
      shots_per_angle: {description: "shots at each angle [-]", type: integer, minimum: 2, maximum: 10000000, default: 1000}
      arrival_angle_max:
        description: the spin is the median omega r / xi_x of the DC run's bed impacts with impact angle up to this [degree]
        type: number
        exclusiveMinimum: 0
        maximum: 90
        default: 5
  impact_shots_robustness:
    description: Stiff and extreme impact shots, each run at n_c and 2 n_c (results/rebound/robustness.nc).
    type: object
    additionalProperties: false
    default: {}
    properties:
      stiffness:
        description: k_n of the stiffness cases at 30 deg, damping scaled with sqrt(k_n) to keep e_n; each at most 1e12 (as contact.k_n) [m g'/d]
        type: array
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0, maximum: 1.0e+12}
        default: [1.0e+5, 1.0e+6, 1.0e+7, 1.0e+8, 1.0e+9]
      angles:
        description: impact angles of the grazing and normal cases [degree]
        type: array
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0, maximum: 90}
        default: [0.5, 90]
      speeds:
        description: shot speeds of the slow and fast cases, each at most 1000 (as impact_shots.speed) [sqrt(g'd)]
        type: array
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0, maximum: 1000}
        default: [1, 200]
      speed_angles:
        description: impact angles at which the slow and fast cases are shot [degree]
        type: array
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0, maximum: 90}
        default: [5, 90]
      shots: {description: "shots per case [-]", type: integer, minimum: 2, maximum: 10000000, default: 200}
  shot_convergence:
    description: Work-precision study of the impact shots (results/convergence/impact_shots.nc), at impact_shots.speed on the configured bed; its fit uses rebound.fit_to.
    type: object
    additionalProperties: false
    default: {}
    properties:
      steps_per_contact:
        description: n_c of the discretisation study, time steps per normal contact time t_c (dt = t_c / n_c); the same shots at each [-]
        type: array
        minItems: 2
        uniqueItems: true
        items: {type: integer, minimum: 4, maximum: 100000}
        default: [6, 12, 25, 50, 100, 200]
      reference_steps_per_contact:
        description: n_c of the reference the discretisation errors are measured against; above every steps_per_contact (4 x the largest keeps its own error near 6 % of that one's) [-]
        type: integer
        minimum: 8
        maximum: 1000000
        default: 800
      shots:
        description: shots per angle of the discretisation study [-]
        type: integer
        minimum: 2
        maximum: 10000000
        default: 500
      shots_per_angle:
        description: shots per angle N of the statistical study, each run at impact_shots.steps_per_contact [-]
        type: array
        minItems: 2
        uniqueItems: true
        items: {type: integer, minimum: 2, maximum: 10000000}
        default: [100, 250, 500, 1000, 2000, 4000]
      repeats:
        description: independent campaigns (seeds) at each N whose spread is the statistical error [-]
        type: integer
        minimum: 3
        maximum: 10000
        default: 8
      angles:
        description: impact angles theta of both studies [degree], in (0, 90]; at least two, so that the rebound law can be fitted
        type: array
        minItems: 2
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0, maximum: 90}
        default: [3, 10, 30, 90]
  verification:
    description: The optional cross-check of the impact shots against LAMMPS (results/verification/lammps.nc), at impact_shots.speed on the configured bed and contact law, with the seed impact_shots.seed; needs LAMMPS with its GRANULAR package (lmp on PATH).
    type: object
    additionalProperties: false
    default: {}
    properties:
      lammps:
        description: run the cross-check (rule lammps_verification) as part of the workflow and show it in the report [-]
        type: boolean
        default: false
      shots_per_angle:
        description: shots at each angle, the same start states in both codes [-]
        type: integer
        minimum: 2
        maximum: 1000000
        default: 520
      angles:
        description: impact angles theta of the cross-check [degree], in (0, 90]
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0, maximum: 90}
        default: [3, 10, 30, 90]
      saltpipe_steps_per_contact:
        description: n_c of saltpipe's compared run (dt = t_c / n_c); 400 keeps saltpipe's own time-step error below 1e-5, so that the difference measures the codes; the run at impact_shots.steps_per_contact is reported beside [-]
        type: integer
        minimum: 4
        maximum: 100000
        default: 400
  pt_analytic:
    description: Defaults of the analytical PT family, for every case (a case may override them).
    type: object
    additionalProperties: false
    default: {}
    properties:
      members:
        description: number of family members, both M = 0 ends and the fold included [-]
        type: integer
        minimum: 5
        maximum: 100000
        default: 400
      spacing:
        description: "member spacing in w: cosine (clustered at both ends, for log-scaled M axes) or uniform [-]"
        enum: [cosine, uniform]
        default: cosine
      jacobian_fd_step:
        description: relative step of the finite-difference check of the stability Jacobian [1]
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e-2
        default: 1.0e-6
  pt_numeric:
    description: Defaults of the numerical PT family (collocation with solve_bvp; shooting cross-check), for every case (a case may override them).
    type: object
    additionalProperties: false
    default: {}
    properties:
      members: {description: "family members between the two M = 0 ends, cosine-spaced in w (the fold is added) [-]", type: integer, minimum: 5, maximum: 100000, default: 101}
      tolerance: {description: "solve_bvp tolerance; near the M = 0 ends it is relaxed 100-fold where needed (see solver_message) [1]", type: number, exclusiveMinimum: 0, maximum: 0.1, default: 1.0e-6}
      initial_nodes: {description: "uniform nodes of the initial mesh, besides the apex cluster; at most max_nodes [-]", type: integer, minimum: 5, maximum: 100000, default: 41}
      max_nodes: {description: "largest collocation mesh [-]", type: integer, minimum: 100, maximum: 10000000, default: 5000}
      concentration_cap: {description: "c_max of the smooth cap c_max tanh(c/c_max) of c inside 1/(1 - c) of eq. (2.4) [1]", type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.6}
      cap_alternative: {description: "second c_max, to report the sensitivity of M and Q to the cap [1]", type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.3}
      shooting_rtol: {description: "relative tolerance of the shooting cross-check (DOP853) [1]", type: number, exclusiveMinimum: 0, maximum: 1.0e-3, default: 1.0e-11}
      jacobian_fd_step: {description: "relative step of the central differences of re-solves: the stability Jacobian of a shot member, the check of a collocation member's implicit one [1]", type: number, exclusiveMinimum: 0, maximum: 1.0e-2, default: 1.0e-5}
      step_check_every: {description: "check the stability Jacobian on every n-th member: the implicit one against central differences, a shot member's with its step doubled [-]", type: integer, minimum: 1, default: 10}
      cap_check_every: {description: "solve every n-th member again with cap_alternative [-]", type: integer, minimum: 1, default: 10}
      profile_heights: {description: "points of the normalised height grid y/H of the profiles [-]", type: integer, minimum: 3, maximum: 100000, default: 101}
      profile_hold_ups:
        description: hold-ups M of the stable-branch members whose profiles are stored (figures 7, 8), each once [rho_p d]
        type: array
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0}
        default: [1.9e-4, 1.6e-3, 1.2e-2, 3.1e-2]
  pt_convergence:
    description: Error against cost of the numerical PT (results/convergence/pt_numeric.nc), for figures.main_case.
    type: object
    additionalProperties: false
    default: {}
    properties:
      tolerances:
        description: solve_bvp tolerances to try [1]
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0}
        default: [1.0e-3, 1.0e-4, 1.0e-5, 1.0e-6, 1.0e-7]
      initial_nodes:
        description: initial uniform mesh sizes to try, each at most pt_numeric.max_nodes [-]
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: integer, minimum: 5}
        default: [11, 41, 161]
      shooting_rtols:
        description: shooting rtols to try; the smallest is the reference [1]
        type: array
        minItems: 2
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0}
        default: [1.0e-6, 1.0e-8, 1.0e-12]
  dc_convergence:
    description: Error against cost of the DC runs (results/convergence/dc/<knob>.nc), for figures.main_case at one hold-up in a reduced domain, every other setting as in its dc section; in each list of knobs the last value is the reference.
    type: object
    additionalProperties: false
    default: {}
    properties:
      hold_up:
        description: hold-up M of the study; at most 1 (as a case's dc.hold_ups) [rho_p d]
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 1.2e-2
      domain_length:
        description: streamwise domain length of the study's runs (knob domain_length overrides it) [d]
        type: number
        minimum: 16
        default: 1024
      averaging_time:
        description: averaging window of the study's runs (knob averaging_time overrides it) [sqrt(d/g')]
        type: number
        exclusiveMinimum: 0
        default: 1000
      max_time:
        description: simulated time limit of the study's runs (transient + window) [sqrt(d/g')]
        type: number
        exclusiveMinimum: 0
        default: 3000
      seeds:
        description: independent seeds per setting (their spread gives the statistical error) [-]
        type: integer
        minimum: 2
        default: 4
      seed:
        description: first seed of the study [-]
        type: integer
        minimum: 0
        default: 101
      knobs:
        description: values of each knob to try; seeds is the number of seeds averaged [-]
        type: object
        additionalProperties: false
        default: {}
        properties:
          steps_per_contact:
            description: contact steps per contact duration n_c [-]
            type: array
            minItems: 2
            uniqueItems: true
            items: {type: integer, minimum: 4}
            default: [12, 25, 50, 100]
          flight_step:
            description: longest free-flight step [sqrt(d/g')]
            type: array
            minItems: 2
            uniqueItems: true
            items: {type: number, exclusiveMinimum: 0}
            default: [0.5, 0.2, 0.1, 0.05]
          fluid_interval:
            description: fluid-update intervals (must divide dc.block_time) [sqrt(d/g')]
            type: array
            minItems: 2
            uniqueItems: true
            items: {type: number, exclusiveMinimum: 0}
            default: [2, 1, 0.5, 0.25, 0.125]
          fluid_averaging_time:
            description: times of the moving average of the moments fed to the fluid; the last, normally 0 (none), is the reference [sqrt(d/g')]
            type: array
            minItems: 2
            uniqueItems: true
            items: {type: number, minimum: 0}
            default: [2, 1, 0.5, 0]
          averaging_time:
            description: averaging windows [sqrt(d/g')]
            type: array
            minItems: 2
            uniqueItems: true
            items: {type: number, exclusiveMinimum: 0}
            default: [250, 500, 1000, 2000]
          domain_length:
            description: domain lengths [d]
            type: array
            minItems: 2
            uniqueItems: true
            items: {type: number, minimum: 16}
            default: [256, 512, 1024, 2048, 5120]
          seeds:
            description: numbers of seeds averaged, each once (the largest, at least 2, is run; the DC runs of the cases use 1) [-]
            type: array
            minItems: 2
            uniqueItems: true
            items: {type: integer, minimum: 1}
            default: [1, 2, 4, 8]
  dc_extremes:
    description: DC runs in stiff and extreme cases (results/convergence/dc_extremes.nc), each in a reduced domain with the top-level dc settings otherwise.
    type: object
    additionalProperties: false
    default: {}
    properties:
      domain_length:
        description: streamwise domain length of these runs [d]
        type: number
        minimum: 16
        default: 512
      averaging_time:
        description: averaging window of these runs [sqrt(d/g')]
        type: number
        exclusiveMinimum: 0
        default: 500
      max_time:
        description: simulated time limit of these runs [sqrt(d/g')]
        type: number
        exclusiveMinimum: 0
        default: 1500
      seed:
        description: seed of the first run (run i uses seed + i) [-]
        type: integer
        minimum: 0
        default: 201
      runs:
        description: the cases; k_n (optional) overrides contact.k_n [-]
        type: array
        default: []
        items:
          type: object
          additionalProperties: false
          required: [label, St, Sh, hold_up]
          properties:
            label: {description: "what the case tests [-]", type: string}
            St: {description: "Stokes number; at most 1e6 (as a case's St) [1]", type: number, exclusiveMinimum: 0, maximum: 1.0e+6}
            Sh: {description: "Shields number; at most 1e4 (as a case's Sh) [1]", type: number, exclusiveMinimum: 0, maximum: 1.0e+4}
            hold_up: {description: "hold-up M; at most 1 (as a case's dc.hold_ups) [rho_p d]", type: number, exclusiveMinimum: 0, maximum: 1}
            k_n: {description: "contact stiffness, replacing contact.k_n; at most 1e12 (as contact.k_n) [m g'/d]", type: number, exclusiveMinimum: 0, maximum: 1.0e+12}
  studies:
    description: Physical studies beyond the paper's model, each off by default (results/studies/).
    type: object
    additionalProperties: false
    default: {}
    properties:
      fluid_torque:
        description: "The main case's DC grid (or hold_ups of it, with its seeds) re-run with dc.fluid_torque = stokes, beside its own runs (fluid_torque none) and the stable numerical PT: results/studies/fluid_torque/<case>.nc, its figure results/figures/study_fluid_torque.{pdf,png} and a report section; needs dc.fluid_torque = none."
        type: object
        additionalProperties: false
        default: {}
        properties:
          run: {description: "make the study (all and the report ask for it) [-]", type: boolean, default: false}
          hold_ups:
            description: "the hold-ups of the study, each one of the main case's dc.hold_ups; empty (the default): the whole grid [rho_p d]"
            type: array
            uniqueItems: true
            items: {type: number, exclusiveMinimum: 0}
            default: []
      random_bed:
        description: "The main case's DC runs at hold_ups re-run on a random bed (dc.bed_variant = random: the bed section's polydispersity and seed) with the fitted rebound law left as it is, beside the grid's own runs on the regular bed: Q, H, L and the impact-speed PDFs of both jump families on both beds (results/studies/random_bed/<case>.nc, results/figures/study_random_bed.{pdf,png}, a report section); needs the grid on a regular bed and bed.polydispersity > 0."
        type: object
        additionalProperties: false
        default: {}
        properties:
          run: {description: "make the study (all and the report ask for it) [-]", type: boolean, default: false}
          hold_ups:
            description: "the hold-ups of the study, each one of the main case's dc.hold_ups; empty: the whole grid [rho_p d]"
            type: array
            uniqueItems: true
            items: {type: number, exclusiveMinimum: 0}
            default: [1.2e-2, 3.1e-2]
      collisions:
        description: "The main case's DC grid (or hold_ups of it) re-run with binary collisions between moving particles (dc.collisions = binary), beside the grid's own collision-free runs: Q, H, L, the collision rate and the fraction of jumps with a mid-air collision against M, and the M above which collisions change Q by more than two standard errors (results/studies/collisions/<case>.nc, results/figures/study_collisions.{pdf,png}, a report section); needs dc.collisions = none and dc.mode = multirate for the grid."
        type: object
        additionalProperties: false
        default: {}
        properties:
          run: {description: "make the study (all and the report ask for it) [-]", type: boolean, default: false}
          hold_ups:
            description: "the hold-ups of the study, each one of the main case's dc.hold_ups; empty (the default): the whole grid [rho_p d]"
            type: array
            uniqueItems: true
            items: {type: number, exclusiveMinimum: 0}
            default: []
          grid_height:
            description: "top of the fluid grid of the runs with collisions (dc.grid_height of the grid's runs is kept): collisions at the top of the layer launch particles to thousands of d (at M = 1.2e-2: the fluid grid of 2000 d is left at t = 640 and the run is flagged runaway; with 20000 it converges); at most 1e5 [d]"
            type: number
            exclusiveMinimum: 0
            maximum: 1.0e+5
            default: 20000
          fluid_solve:
            description: "dc.fluid_solve of the runs with collisions (the grid's runs keep theirs): sparse (the default) solves their tall column, with particles thousands of d up and few bins occupied, at a cost by occupied bins (5x less per solve at 12000 bins); full, the grid's solve [-]"
            enum: [full, sparse]
            default: sparse
      threshold:
        description: "the onset of deposition of one case located by bisection in the hold-up M (DC runs from the grid's initial state, particles at rest, at the bracket's rounded midpoints, each with `seeds` replicates and more up to `max_seeds` while the seed-mean frozen fraction is within two standard errors of dc.deposition_fraction), and the M of the largest flux Q from a quadratic fit in ln M: results/studies/threshold/<case>.nc (the runs: results/studies/threshold/<case>/M<value>_r<replicate>.nc, the steps: step<k>.json), its figure results/figures/study_threshold.{pdf,png} and a report section"
        type: object
        additionalProperties: false
        default: {}
        properties:
          run: {description: "make the study in the default build and the report: true or false (the default) [-]", type: boolean, default: false}
          bracket:
            description: "[lower, upper] hold-ups bracketing the onset of deposition, 0 < lower < upper: the bisection assumes no deposition at lower and deposition at upper (the outcome says when every decision went one way) [rho_p d]"
            type: array
            minItems: 2
            maxItems: 2
            items: {type: number, exclusiveMinimum: 0, maximum: 1}
            default: [0.031, 0.05]
          tolerance: {description: "relative tolerance: the bisection stops when the bracket's half-width over its midpoint, (upper - lower)/(upper + lower), is at most this; M_c is the midpoint, its error the half-width; at least 1e-4 (the midpoints are rounded to at most six significant figures, their names) [1]", type: number, minimum: 1.0e-4, exclusiveMaximum: 1, default: 0.05}
          seeds: {description: "replicates (seeds) run at each midpoint first, at least 2 (the standard error needs two) [-]", type: integer, minimum: 2, default: 3}
          max_seeds: {description: "cap on the replicates at one midpoint: while undecided, `seeds` more are run up to this; at the cap the bisection stops, its outcome undecided; >= seeds [-]", type: integer, minimum: 2, default: 9}
          max_steps: {description: "most steps (rounds of runs: a new midpoint or more seeds at the same one) of the bisection; it stops there, its outcome max_steps [-]", type: integer, minimum: 1, maximum: 50, default: 8}
          case:
            description: "the case (St, Sh) of the study, one of the cases; left out: figures.main_case"
            type: object
            additionalProperties: false
            required: [St, Sh]
            properties:
              St: {description: "Stokes number St [1]", type: number, exclusiveMinimum: 0}
              Sh: {description: "Shields number Sh [1]", type: number, exclusiveMinimum: 0}
      law_uncertainty:
        description: "The rebound law's statistical uncertainty carried through the PT: the numerical PT family of figures.main_case (at its pt_numeric settings) and the analytical Sh_c(St) (on the St grid of critical_shields) solved for each of the first `samples` bootstrap samples of the fitted law (law.nc rebound_law_samples), beside the fitted and the paper's law: results/studies/law_uncertainty/<case>.nc, its figure results/figures/study_law_uncertainty.{pdf,png}, the bands on figures 3 and 13 and a report section"
        type: object
        additionalProperties: false
        default: {}
        properties:
          samples:
            description: "bootstrap samples K of the fitted law to solve, the first K of law.nc (about 3 s of CPU each at the full config's pt_numeric settings); 0 (the default) switches the study off; needs rebound.source = fitted and K <= rebound.bootstrap [-]"
            type: integer
            minimum: 0
            maximum: 100000
            default: 0
  pt_extremes:
    description: Stiff and extreme cases of the numerical PT (results/convergence/pt_numeric_extremes.nc).
    type: object
    additionalProperties: false
    default: {}
    properties:
      St:
        description: Stokes numbers, each at most 1e6 (as a case's St) [1]
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0, maximum: 1.0e+6}
        default: [10, 100, 1000]
      shields_factors:
        description: Sh / Sh_c(St) of the cases [1]
        type: array
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 1}
        default: [1.2, 2, 10]
      near_threshold: {description: "Sh / Sh_c of the case just above threshold [1]", type: number, exclusiveMinimum: 1, default: 1.001}
  trajectory:
    description: The single trajectory of figure 12 (analytical PT; independent of Sh).
    type: object
    additionalProperties: false
    default: {}
    properties:
      St: {description: "fall Stokes number St [1]", type: number, exclusiveMinimum: 0, default: 100}
      rebound_vy: {description: "vertical rebound velocity w = xi_y+(0) [sqrt(g'd)]", type: number, exclusiveMinimum: 0, default: 100}
      samples: {description: "number of time samples over one flight [-]", type: integer, minimum: 3, maximum: 1000000, default: 401}
  critical_shields:
    description: The critical Shields number Sh_c(St) and the curves S(0)(w) of figure 13.
    type: object
    additionalProperties: false
    default: {}
    properties:
      St_min: {description: "smallest St of the Sh_c table [1]", type: number, exclusiveMinimum: 0, default: 10}
      St_max: {description: "largest St of the Sh_c table [1]", type: number, exclusiveMinimum: 0, default: 1000}
      count: {description: "number of St values, spaced evenly in log St [-]", type: integer, minimum: 2, maximum: 100000, default: 200}
      curves_St:
        description: St of the curves S(0)(w) of figure 13(a), each once [1]
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0}
        default: [20, 30, 40, 50, 60, 100]
      curves_rebound_vy_min: {description: "smallest w of the curves [sqrt(g'd)]", type: number, exclusiveMinimum: 0, default: 0.5}
      curves_rebound_vy_max: {description: "largest w of the curves [sqrt(g'd)]", type: number, exclusiveMinimum: 0, default: 200}
      curves_samples: {description: "samples per curve, spaced evenly in log w [-]", type: integer, minimum: 2, maximum: 1000000, default: 400}
  dc:
    description: Defaults of the DC simulations (paper 2.3) for every case; the hold-up grid of a case is cases[i].dc.hold_ups.
    type: object
    additionalProperties: false
    default: {}
    properties:
      seed: {description: "seed of the particle diameters; each run's own seed is a hash of it, its case and its M (config.run_seed), so a grid edit changes no other run [-]", type: integer, minimum: 0, default: 11}
      domain_length: {description: "streamwise length of the periodic domain (width 1); at most 1e6 (the particles are M L / (pi/6) of them: 2e5 at M = 0.1) [d]", type: number, exclusiveMinimum: 0, maximum: 1.0e+6, default: 5120}
      polydispersity: {description: "particle diameters uniform in [1 - p, 1 + p] [1]", type: number, minimum: 0, maximum: 0.5, default: 0.1}
      fluid_origin: {description: "where y = 0 (U = 0) sits: top of the bed spheres or their centres [-]", enum: [top, centres], default: top}
      bin_height: {description: "height of the fluid grid's bins and of the output profiles; the grid holds dc.grid_height / dc.bin_height bins in memory (resources.max_memory_gb) [d]", type: number, exclusiveMinimum: 0, maximum: 10, default: 0.5}
      grid_height: {description: "top of the fluid grid (above the highest jumps: a DC job warns when it starts if this is below twice the case's highest analytical PT jump); above it S = Sh; at least dc.bin_height, at most 1e5 (grid_height / bin_height bins, held in memory) [d]", type: number, exclusiveMinimum: 0, maximum: 1.0e+5, default: 2000}
      fluid_interval: {description: "interval between fluid updates; the profile is frozen in between. The momentum balance's error is first order in it (at M = 5e-2: s(0) exceeds the bed's share by 2.4 % at 0.5, 0.7 % at 0.25) [sqrt(d/g')]", type: number, exclusiveMinimum: 0, maximum: 100, default: 0.25}
      fluid_averaging_time: {description: "time of an exponential moving average of the particle moments fed to the fluid; 0 (the default, the paper's choice): none, each update takes the ensemble average (2.14) over the particles in each slice at that instant. A moving average over few particles biases the drag the fluid loses against the drag the particles feel (a covariance of order 1/N): see the DC work-precision study [sqrt(d/g')]", type: number, minimum: 0, default: 0}
      flight_step: {description: "longest closed-form flight step (multirate mode) [sqrt(d/g')]", type: number, exclusiveMinimum: 0, default: 0.5}
      steps_per_contact: {description: "contact time / contact time step n_c [-]", type: integer, minimum: 5, maximum: 10000, default: 50}
      mode: {description: "multirate (closed-form flight, event-located contacts) or uniform (fine step everywhere: the reference) [-]", enum: [multirate, uniform], default: multirate}
      coupling: {description: "two_way (the fluid responds to the particles) or one_way (undisturbed profile U = St Sh y) [-]", enum: [two_way, one_way], default: two_way}
      fluid_torque: {description: "fluid torque on the particles' spin: none (eq. 2.13, the paper's model: a particle keeps its spin through its flight) or stokes (the Stokes torque relaxes the spin towards half the fluid vorticity, dw/dt = -(10/3) C_D (w + U'/2), at the rate 60/St [sqrt(g'/d)]; its reaction on the fluid is neglected) [-]", enum: [none, stokes], default: none}
      fluid_solve: {description: "how the fluid is solved each fluid interval: full (the tridiagonal system over every bin up to the highest particle, the default) or sparse (the stretches of empty bins eliminated in closed form, S constant and U linear across them: the same solution to round-off, a cost by occupied bins rather than by the column's height; for tall, thinly occupied columns such as the collisions study's; its last bits differ from full's, and a collision-free run with it compiles its own kernel on first use) [-]", enum: [full, sparse], default: full}
      collisions: {description: "collisions between moving particles: none (the paper's model: particles interact only through the fluid) or binary (two spheres in flight that meet collide with the contact law of Table 1, the pair's effective mass m_i m_j / (m_i + m_j); or count (the paper's collision-free motion, with the contacts it passes through located and counted as binary would find them: the collision outputs of binary, no change of any other output); binary and count need mode multirate and fluid_interval <= flight_step; see src/saltpipe/dc/collisions.py) [-]", enum: [none, binary, count], default: none}
      bed_variant: {description: "the bed under the DC runs: inherit (the bed section's variant, the default), regular (equal diameters) or random (the bed section's polydispersity); a DC-only override: the impact shots and the fitted rebound law keep the bed section's bed, so the law is left as it is [-]", enum: [inherit, regular, random], default: inherit}
      freeze_speed: {description: "a particle in a pocket slower than this, held by the pocket against the drag, is frozen; 0: never [sqrt(g'd)]", type: number, minimum: 0, default: 0.01}
      deposition_fraction: {description: "time-averaged frozen fraction of the hold-up above which a run is flagged as deposition [1]", type: number, minimum: 0, maximum: 1, default: 0.01}
      family_split_height: {description: "jump height separating the low and the high (energetic) family [d]", type: number, exclusiveMinimum: 0, default: 15}
      bed_layer: {description: "c(0) is the mean concentration of the layer 0 < y < bed_layer [d]", type: number, exclusiveMinimum: 0, default: 1}
      transient_min: {description: "no steady state is declared before this time [sqrt(d/g')]", type: number, minimum: 0, default: 200}
      steady_window: {description: "window of the stationarity test of the flux [sqrt(d/g')]", type: number, exclusiveMinimum: 0, default: 200}
      steady_tolerance: {description: "relative change of the windowed mean flux accepted as stationary [1]", type: number, exclusiveMinimum: 0, default: 0.05}
      averaging_time: {description: "averaging window after the steady state is reached (>= 2000 for the paper's statistics) [sqrt(d/g')]", type: number, exclusiveMinimum: 0, default: 2000}
      max_time: {description: "a run that is not steady by max_time - averaging_time averages anyway, flagged not_steady; at most 1e7 (a run must end: 1e7 time units take hours at M = 0.1) [sqrt(d/g')]", type: number, exclusiveMinimum: 0, maximum: 1.0e+7, default: 6000}
      block_time: {description: "block length of the block-average errors and of the driver's chunks, a multiple of fluid_interval [sqrt(d/g')]", type: number, exclusiveMinimum: 0, default: 100}
      checkpoint_interval: {description: "simulated time between checkpoints [sqrt(d/g')]", type: number, exclusiveMinimum: 0, default: 1000}
      progress_interval: {description: "simulated time between progress messages in the log [sqrt(d/g')]", type: number, exclusiveMinimum: 0, default: 1000}
      initial_height: {description: "initial gap between the particles' bottoms and the bed top [d]", type: number, minimum: 0, default: 2}
      initial_spacing: {description: "initial distance between neighbouring particles' centres in the row; at least 1, and at least the largest diameter 1 + dc.polydispersity (the particles may not overlap) [d]", type: number, minimum: 1, default: 2}
      max_contact_steps: {description: "contact steps of one particle in one call before the contact phase yields; a phase that yields goes on at the next cycle, so this bounds no work: dc.stall_step_budget does [-]", type: integer, minimum: 1000, default: 10000000}
      stall_max_cycles: {description: "flight steps and contact phases one particle may take in one fluid interval; past it the particle is taken out of the run (a stall by the guard 'cycles', the run flagged failed_stalled_particles) [-]", type: integer, minimum: 100, maximum: 1.0e+9, default: 100000}
      stall_step_budget: {description: "contact steps one particle may take in one fluid interval, in intervals' worth of contact steps: the guard allows stall_step_budget x fluid_interval / dt + 1000 (dt = t_c / n_c); past it the particle is taken out of the run (a stall by the guard 'step budget'). With dc.scaling = auto it is multiplied by max(1, |xi-|_PT / 150), |xi-|_PT the impact speed of the case's stable numerical PT nearest the run's M (150: about the paper's main case's largest, at M -> 0): a particle skimming the bed at speed v crosses v / 150 times more bed spheres in an interval [-]", type: number, exclusiveMinimum: 0, maximum: 1.0e+6, default: 20}
      scaling: {description: "the numerics of a run: fixed (the settings as written: the paper's configs) or auto (they follow the run: the averaging window extends until it holds dc.audit.min_flights mean flight times, up to max_time; max_time, transient_min and steady_window are multiplied by max(1, t_f / t_f,main), rounded up to multiples of block_time; grid_height becomes max(grid_height, 3 H), at most 1e5; stall_step_budget scales with the impact speed (its description); t_f, H and the impact speed are those of the case's stable numerical PT member nearest the run's M, t_f,main the main case's nearest the same M. A case without a stable member keeps the settings as written, and its log says so). Default fixed, and auto under sweep.dc [-]", enum: [fixed, auto], default: fixed}
      k_n_scaling: {description: "a departure from Table 1 for the DC runs only (the impact shots and the rebound-law fit keep the contact section): none (contact.k_n as written) or overlap (k_n multiplied by max(1, (v / v_main)^2), gamma_n and gamma_t by its square root, so that e_n and the contact's restitution are kept and the expected overlap, of order v sqrt(m / k_n), stays at the main case's; v and v_main the impact speeds of the stable numerical PT members nearest the run's M of the case and of the main case; the contact time step follows). The run file records the contact law it used [-]", enum: [none, overlap], default: none}
      audit:
        description: "the validity checks of every DC run (its file stores each with its measured number): a run with every check within bounds is converged, with a warning converged_with_warnings (status 4), with a check past its failure bound invalid_numerics (status 5)"
        type: object
        additionalProperties: false
        default: {}
        properties:
          overlap_warn: {description: "the 99th percentile of the largest overlap of each contact (bed: over the particle's diameter; pair: over the sum of the radii) above which a run is warned [1]", type: number, exclusiveMinimum: 0, default: 0.05}
          overlap_fail: {description: "the same percentile above which a run is invalid_numerics [1]", type: number, exclusiveMinimum: 0, default: 0.2}
          travel_warn: {description: "the 99th percentile over the averaging window's bed impacts of the contact's travel, the impact speed times the normal contact time t_c over d, above which a run is warned: a grazing contact then slides a tenth of a bed sphere or more while it lasts, and its rebound depends on k_n (the impact shots at 3 degrees lose 5 % of e_y between speeds 20 and 50, travels 0.02 and 0.05, 14 % at 100 and 30 % at 200; the paper's DC runs reach 0.03-0.26: at St = 100, Sh = 0.05, M = 1.6e-3 (0.17) their flux is 0.52, 0.68, 0.74 and 0.76 with k_n = 1e7, 1e8, 1e9 and 1e10) [1]", type: number, exclusiveMinimum: 0, default: 0.1}
          travel_fail: {description: "the same percentile above which a run is invalid_numerics: a contact lasts as long as crossing a bed sphere, and the bounce is not the short impact of Table 1's contact model (contact.k_n, or dc.k_n_scaling = overlap, which keeps the travel at the main case's) [1]", type: number, exclusiveMinimum: 0, default: 1.0}
          min_flights: {description: "mean flight times the averaging window must hold (window length over the mean flight time of its jumps), else a warning [-]", type: number, minimum: 0, default: 20}
          drift_sigmas: {description: "the flux's drift between the halves of the averaging window, in standard errors of their difference (block averages), above which a run is warned [-]", type: number, exclusiveMinimum: 0, default: 2}
          grid_fraction_warn: {description: "the highest particle centre (at a fluid update, whole run) over dc.grid_height above which a run is warned: above the grid U is the undisturbed flow's linear extension [1]", type: number, exclusiveMinimum: 0, default: 0.5}
  figures:
    description: Rendering of the figures.
    type: object
    additionalProperties: false
    default: {}
    properties:
      dpi: {description: "resolution of the PNG files [dots per inch]", type: integer, minimum: 50, maximum: 1200, default: 300}
      main_case:
        description: the case of figures 3-8 (the paper's St = 100, Sh = 0.05); one of cases; default the first case
        type: object
        additionalProperties: false
        required: [St, Sh]
        properties:
          St: {description: "St [1]", type: number, exclusiveMinimum: 0}
          Sh: {description: "Sh [1]", type: number, exclusiveMinimum: 0}
      fig14_cases:
        description: the cases of figure 14, each one of cases, each once; default every case
        type: array
        uniqueItems: true
        items:
          type: object
          additionalProperties: false
          required: [St, Sh]
          properties:
            St: {description: "St [1]", type: number, exclusiveMinimum: 0}
            Sh: {description: "Sh [1]", type: number, exclusiveMinimum: 0}
      with_dc:
        description: "figures also draw the DC datasets (and so need the DC runs) when the main case has a DC grid [-]"
        type: boolean
        default: true
      pdf_hold_up: {description: "the DC run of the main case drawn in figures 9-11 and in figure 2; one of its dc.hold_ups [rho_p d]", type: number, exclusiveMinimum: 0, default: 0.012}
  cases:
    description: The (St, Sh) cases of the study, each with its per-stage settings; at most 200, the sweep's included (each case schedules its own PT, stability and DC jobs); may be empty or absent with a sweep section.
    type: array
    maxItems: 200
    items:
      type: object
      additionalProperties: false
      required: [St, Sh]
      properties:
        St: {description: "fall Stokes number St [1], positive; at most 1e6 (C_D = 18/St below 2e-5: the flights no longer differ from vacuum and the solvers' time scales overflow)", type: number, exclusiveMinimum: 0, maximum: 1.0e+6}
        Sh: {description: "Shields number Sh [1], positive; at most 1e4 (a bound against typos: the transport threshold Sh_c, about 150 / St^2, lies below it for St above 0.13)", type: number, exclusiveMinimum: 0, maximum: 1.0e+4}
        pt_analytic:
          description: Per-case settings of the analytical PT family; missing keys take the values of the top-level pt_analytic section.
          type: object
          additionalProperties: false
          default: {}
          properties:
            members: {description: "as pt_analytic.members [-]", type: integer, minimum: 5, maximum: 100000}
            spacing: {description: "as pt_analytic.spacing [-]", enum: [cosine, uniform]}
            jacobian_fd_step: {description: "as pt_analytic.jacobian_fd_step [1]", type: number, exclusiveMinimum: 0, maximum: 1.0e-2}
        dc: &case_dc
          description: Per-case DC settings; hold_ups is the case's M grid; other keys override the top-level dc section.
          type: object
          additionalProperties: false
          default: {}
          properties:
            hold_ups:
              description: "the hold-ups M of the DC runs of this case, in one of three forms: a list of M, used as written; {from, to, count}, count values spaced evenly in log M from `from` to `to`, each rounded to 2 significant figures; or {fold_fractions: [f, ...]}, the fractions (0, 1] of the case's numerical-PT fold M_max, rounded to 2 significant figures once its pt_numeric has run (a checkpoint; with from, to and count beside them as the grid of a case without a fold). Each M at most 1 (more than a close-packed layer per bed area; the paper's range ends at 0.1), at most 500 of them (each is a DC job: a larger grid builds a DAG for minutes before anything runs) [rho_p d]"
              type: [array, object]
              maxItems: 500
              items: {type: number, exclusiveMinimum: 0, maximum: 1}
              additionalProperties: false
              properties:
                from: {description: "the smallest M of a range [rho_p d]", type: number, exclusiveMinimum: 0, maximum: 1}
                to: {description: "the largest M of a range [rho_p d]", type: number, exclusiveMinimum: 0, maximum: 1}
                count: {description: "the number of M of a range, spaced evenly in log M [-]", type: integer, minimum: 1, maximum: 500}
                fold_fractions: {description: "fractions of the case's numerical-PT fold M_max [1]", type: array, minItems: 1, maxItems: 500, items: {type: number, exclusiveMinimum: 0, maximum: 1}}
              default: []
            seed: {description: "as dc.seed [-]", type: integer, minimum: 0}
            averaging_time: {description: "as dc.averaging_time [sqrt(d/g')]", type: number, exclusiveMinimum: 0}
            max_time: {description: "as dc.max_time [sqrt(d/g')]", type: number, exclusiveMinimum: 0, maximum: 1.0e+7}
            domain_length: {description: "as dc.domain_length [d]", type: number, exclusiveMinimum: 0, maximum: 1.0e+6}
            grid_height: {description: "as dc.grid_height [d]", type: number, exclusiveMinimum: 0, maximum: 1.0e+5}
            scaling: {description: "as dc.scaling (the default under sweep.dc: auto) [-]", enum: [fixed, auto]}
            k_n_scaling: {description: "as dc.k_n_scaling [-]", enum: [none, overlap]}
            collisions: {description: "as dc.collisions [-]", enum: [none, binary, count]}
        sweep_point:
          description: "set by the expansion of the sweep section, not by hand: the case was generated by the sweep (with the Sh over the analytical Sh_c of the paper's law it was generated from, if given so)"
          type: object
          additionalProperties: false
          properties:
            Sh_over_critical: {description: "Sh / Sh_c the case was generated from [1]", type: number, exclusiveMinimum: 0}
        pt_numeric:
          description: Per-case settings of the numerical PT family; missing keys take the values of the top-level pt_numeric section.
          type: object
          additionalProperties: false
          default: {}
          properties:
            members: {description: "as pt_numeric.members [-]", type: integer, minimum: 5, maximum: 100000}
            tolerance: {description: "as pt_numeric.tolerance [1]", type: number, exclusiveMinimum: 0, maximum: 0.1}
            profile_hold_ups:
              description: as pt_numeric.profile_hold_ups [rho_p d]
              type: array
              uniqueItems: true
              items: {type: number, exclusiveMinimum: 0}
  sweep:
    description: "A grid of cases, St x Sh (or St x Sh_over_critical), expanded at validation into cases after the explicit ones (St-major); a generated case equal to an explicit one is that case, whose settings win. Its dc section is a case's dc (hold_ups in any of its forms) with dc.scaling = auto by default; a sweep turns dc_check on by default."
    type: object
    additionalProperties: false
    required: [St]
    properties:
      St:
        description: "the Stokes numbers St of the grid [1]"
        type: array
        minItems: 1
        maxItems: 200
        items: {type: number, exclusiveMinimum: 0, maximum: 1.0e+6}
      Sh:
        description: "the Shields numbers Sh of the grid (give Sh or Sh_over_critical) [1]"
        type: array
        minItems: 1
        maxItems: 200
        items: {type: number, exclusiveMinimum: 0, maximum: 1.0e+4}
      Sh_over_critical:
        description: "the grid's Sh as multiples of the transport threshold: Sh = Sh_over_critical x Sh_c(St), Sh_c the analytical PT's with the paper's rebound law (rebound.paper, known before any job runs), rounded to 3 significant figures; the output files store Sh over the analytical and the numerical Sh_c of the law actually used (give Sh or Sh_over_critical) [1]"
        type: array
        minItems: 1
        maxItems: 200
        items: {type: number, exclusiveMinimum: 0, maximum: 1.0e+6}
      dc: *case_dc
      pt_numeric:
        description: Per-case settings of the numerical PT family of every case of the grid (as cases[i].pt_numeric).
        type: object
        additionalProperties: false
        default: {}
        properties:
          members: {description: "as pt_numeric.members [-]", type: integer, minimum: 5, maximum: 100000}
          tolerance: {description: "as pt_numeric.tolerance [1]", type: number, exclusiveMinimum: 0, maximum: 0.1}
  resources:
    description: "What one job may use, checked before any job runs."
    type: object
    additionalProperties: false
    default: {}
    properties:
      max_memory_gb:
        description: "the memory one DC run may hold: a config whose run would hold more, by the lower bound params.dc_memory_bytes (its particles and their records, the fluid grid's dc.grid_height / dc.bin_height bins, the time series' dc.max_time / dc.fluid_interval rows), is refused naming the keys; 8 suits a laptop; raise it on a larger machine [GB]"
        type: number
        exclusiveMinimum: 0
        default: 8
  dc_check:
    description: "A small convergence check of every case with a DC grid: at the grid's hold-up nearest the geometric mean of its hold-ups (the lower of two), the run again with a second seed, with twice n_c and with twice the fluid grid's height; the differences with their errors go into the case's DC file. (The main case's full work-precision study is dc_convergence.)"
    type: object
    additionalProperties: false
    default: {}
    properties:
      run: {description: "make the check: true by default when the config has a sweep section, false otherwise [-]", type: boolean}
