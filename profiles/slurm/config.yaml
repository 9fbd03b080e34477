# Snakemake profile for a SLURM cluster (Snakemake >= 8 with snakemake-executor-plugin-slurm):
#
#   pip install -e ".[slurm]"
#   snakemake --executor slurm --profile profiles/slurm                # the full reproduction
#   snakemake --executor slurm --profile profiles/slurm --configfile config/ci.yaml
#
# Every rule uses one core. The sizes below leave ample room over what the jobs need on one
# core (a DC run of config/examples/new-grid.yaml: 2-48 s, under 400 MB peak memory);
# benchmarks/out/ has each job's measured time and max_rss to size them on your cluster.
# Add the account and partition of your cluster under default-resources, or pass them:
#   --default-resources slurm_account=<account> slurm_partition=<partition>

jobs: 50                  # jobs (or group jobs) queued at once
latency-wait: 60          # seconds to wait for a job's outputs on a shared file system
retries: 1                # resubmit a failed job once (a DC run resumes from its checkpoint)

default-resources:
  cpus_per_task: 1
  mem_mb: 2000
  runtime: 30             # minutes
  # slurm_account: <account>
  # slurm_partition: <partition>

set-resources:            # runtime in minutes, mem_mb in MB
  impact_shots:       {cpus_per_task: 1, mem_mb: 2000, runtime: 60}
  rebound_law:        {cpus_per_task: 1, mem_mb: 2000, runtime: 15}
  shot_sensitivity:   {cpus_per_task: 1, mem_mb: 2000, runtime: 60}
  shot_robustness:    {cpus_per_task: 1, mem_mb: 2000, runtime: 60}
  pt_analytic:        {cpus_per_task: 1, mem_mb: 2000, runtime: 15}
  critical_shields:   {cpus_per_task: 1, mem_mb: 2000, runtime: 15}
  pt_trajectory:      {cpus_per_task: 1, mem_mb: 2000, runtime: 15}
  pt_numeric:         {cpus_per_task: 1, mem_mb: 2000, runtime: 60}
  stability:          {cpus_per_task: 1, mem_mb: 2000, runtime: 15}
  pt_extremes:        {cpus_per_task: 1, mem_mb: 2000, runtime: 60}
  pt_convergence:     {cpus_per_task: 1, mem_mb: 2000, runtime: 60}
  dc_run:             {cpus_per_task: 1, mem_mb: 1000, runtime: 60}
  dc_case:            {cpus_per_task: 1, mem_mb: 2000, runtime: 15}
  fig02:              {cpus_per_task: 1, mem_mb: 2000, runtime: 10}
  fig_pt_main:        {cpus_per_task: 1, mem_mb: 2000, runtime: 10}
  fig_dc_pdf:         {cpus_per_task: 1, mem_mb: 2000, runtime: 10}
  fig12:              {cpus_per_task: 1, mem_mb: 2000, runtime: 10}
  fig13:              {cpus_per_task: 1, mem_mb: 2000, runtime: 10}
  fig14:              {cpus_per_task: 1, mem_mb: 2000, runtime: 10}
  fig_pt_convergence: {cpus_per_task: 1, mem_mb: 2000, runtime: 10}
  shot_convergence:   {cpus_per_task: 1, mem_mb: 2000, runtime: 30}
  dc_convergence:     {cpus_per_task: 1, mem_mb: 2000, runtime: 60}
  dc_extremes:        {cpus_per_task: 1, mem_mb: 2000, runtime: 60}
  fig_dc_convergence: {cpus_per_task: 1, mem_mb: 2000, runtime: 10}
  fig_shot_convergence: {cpus_per_task: 1, mem_mb: 2000, runtime: 10}
  report:             {cpus_per_task: 1, mem_mb: 2000, runtime: 10}

# Many short jobs go to SLURM together: the DC runs (seconds to a minute each) in batches of
# 8 per submission (8 cores, 8 x mem_mb, run side by side), and every figure in one
# submission once the datasets it draws exist.
groups:
  dc_run: dc_runs
  fig02: figures
  fig_pt_main: figures
  fig_dc_pdf: figures
  fig12: figures
  fig13: figures
  fig14: figures
  fig_pt_convergence: figures
  fig_dc_convergence: figures
  fig_shot_convergence: figures
group-components:
  dc_runs: 8
  figures: 20
