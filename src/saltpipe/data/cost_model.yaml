# saltpipe plan's stored cost model (saltpipe.plan.model), fitted by benchmarks/plan_accuracy.py --fit
# on one reference run; seconds, and seconds per million of each size of saltpipe.plan.sizes.FEATURES
source: stored defaults fitted on the full reference run (config.yaml, 2 cores, NUMBA_NUM_THREADS=1,
  warm numba cache)
run_start: 2.4
default_start: 2.78
no_benchmark:
  all: 0.0
  report: 2.0
groups:
  compile_kernels:
    start: 1.53
  critical_shields:
    start: 1.38
  dc:
    start: 0.3995
    per_million:
    - 0.0
    - 1.132
  dc_case:
    start: 2.58
  dc_study:
    start: 3.624
    per_million:
    - 0.0
    - 2.992
  fig02:
    start: 2.78
  fig12:
    start: 2.77
  fig13:
    start: 2.59
  fig14:
    start: 2.84
  fig_dc_convergence:
    start: 4.24
  fig_dc_pdf:
    start: 6.43
  fig_pt_convergence:
    start: 2.4
  fig_pt_main:
    start: 6.52
  fig_pt_profiles:
    start: 4.18
  fig_shot_convergence:
    start: 6.28
  fig_study_fluid_torque:
    start: 4.25
  pt_analytic:
    start: 1.407
  pt_convergence:
    start: 5.31
  pt_numeric:
    start: 1.38
    per_million:
    - 9893.0
  pt_trajectory:
    start: 1.29
  rebound_law:
    start: 1.57
  shot_robustness:
    start: 2.85
  shots:
    start: 2.921
    per_million:
    - 0.3269
  stability:
    start: 0.99
  switch_study:
    start: 3.71
