# Snakemake profile for a SLURM cluster (snakemake-executor-plugin-slurm 2.8, pinned in
# requirements.txt). Every job becomes one sbatch job; Snakemake itself runs on the login node and
# only submits and polls. Use it with the workflow config of the sweep, e.g.
#
#   .venv/bin/snakemake --profile profiles/slurm --configfile configs/thesis.yaml
#
# (README.md, "Running on a SLURM cluster"). Any key here can be overridden on the command line
# (`--jobs 50`, `--default-resources slurm_partition=long`, `--slurm-account=lab`); site settings
# such as the account and partition are not set here.
#
# This profile is tested for real by `make test-slurm` (scripts/test-slurm.sh): a single-node SLURM
# cluster on the test machine runs a cut-down configs/ci.yaml through it, and the results must equal
# a local run's. The same test dry-runs every workflow config with this profile and fails if a job
# would be submitted without runtime and memory, or if a timing job (resource timing=1) would not get
# an exclusive node (scripts/check_slurm_run.py plan): a new timing rule must be added below.
#
# The workflow profile profiles/default/ is read too, and it wins key by key: keep cluster settings
# (default-resources, set-resources, jobs...) out of it, or this profile's would be ignored. Its
# `resources: timing=1` also holds here and runs one timing job at a time across the cluster; raise
# it on the command line (--resources timing=20) to run that many, each on its own node.

executor: slurm
# Jobs queued or running at the same time.
jobs: 100
# The shared file system may show a job's outputs a little after the job ends.
latency-wait: 60
# A failed job is not retried: the measurements must not silently change hosts half-way.
retries: 0
keep-going: true

# Status by squeue, which works without SLURM accounting; finished jobs stay visible to squeue for
# MinJobAge (default 300 s), which must be at least three times the first-check delay, or the plugin
# switches back to sacct.
slurm-status-command: squeue
slurm-init-seconds-before-status-checks: 20

# Rules whose threads are `workflow.cores` (the timing jobs and the accuracy references) ask for
# this many CPUs (cpus-per-task); on SLURM `cores` is the largest job, not a total. Set it to your
# nodes' core count (--cores 32); the measured frames themselves use the config's render.threads.
cores: 8

# Every job gets a runtime (minutes) and memory (MB); CPUs follow each rule's `threads`
# (cpus-per-task). These defaults fit the small jobs (mesh building, tables, plots, the paper).
default-resources:
  runtime: 30
  mem_mb: 2000

# No job groups: the job-step plugin runs the jobs of a group one after another, each through its own
# srun and Snakemake, so grouping the many small analysis jobs would serialise them.

# Per rule, where the defaults do not fit.
#   timing jobs (resource timing=1: their wall time is a result): a whole node each (--exclusive), so
#   that no other job shares its caches, memory bandwidth or turbo budget; several can run at once
#   on different nodes if the workflow's timing pool allows it (--resources timing=N, see
#   profiles/default/config.yaml);
#   Valgrind jobs: simulation is 50 to 100 times slower than native and needs several times the
#   memory of the native run.
set-resources:
  # stage prepare (rules/prepare.smk): spx2 is built by refining spx twice (827K tets); spx4, four
  # times (53 million tets, 3.3 GB to build)
  verify_dataset:
    runtime: 10
    mem_mb: 1000
  mesh_dataset:
    runtime: 30
    mem_mb: 6000
  mesh_synthetic:
    runtime: 10
    mem_mb: 1000
  mesh_info:
    runtime: 10
    mem_mb: 4000
  # stage render (rules/render.smk): a measured frame is a timing job; Figure 7.2's renderings are not
  render_frame:
    runtime: 60
    mem_mb: 8000
    slurm_extra: "'--exclusive'"
  render_figure:
    runtime: 30
    mem_mb: 4000
  # stage bench (rules/bench.smk): Google Benchmark repetitions of one case, a timing job
  bench_frame:
    runtime: 120
    mem_mb: 8000
    slurm_extra: "'--exclusive'"
  # stage valgrind (rules/valgrind.smk): Callgrind with cache simulation, spx2 up to 4096 pixels
  callgrind_run:
    runtime: 720
    mem_mb: 16000
  # the accuracy study (rules/accuracy.smk): its runs are timed, its references take every core
  accuracy_reference:
    runtime: 240
    mem_mb: 8000
    slurm_extra: "'--exclusive'"
  accuracy_run:
    runtime: 60
    mem_mb: 8000
    slurm_extra: "'--exclusive'"
  stability_run:
    runtime: 60
    mem_mb: 8000
    slurm_extra: "'--exclusive'"
  # the performance table (rules/performance.smk): timed benchmarks, and Callgrind's instruction counts
  performance_time:
    runtime: 120
    mem_mb: 8000
    slurm_extra: "'--exclusive'"
  performance_ir:
    runtime: 720
    mem_mb: 16000
  performance_ir_authors:
    runtime: 720
    mem_mb: 16000
  # the cluster table (rules/cluster.smk): a timing job whose mpirun starts its processes inside the
  # job's node (srun-launched multi-node frames are not built yet: docs/cluster.md); 24 frames a
  # round, three rounds, and a process per rank holding the whole mesh
  cluster_frames:
    runtime: 240
    mem_mb: 12000
    slurm_extra: "'--exclusive'"
  # the scaling stage (rules/scaling.smk): each frame is a timing job; the largest (53 million tets,
  # 16,384 pixels a side) need the stage's 16 GiB memory limit and the mesh beside it
  scaling_frame:
    runtime: 240
    mem_mb: 24000
    slurm_extra: "'--exclusive'"
  scaling_callgrind:
    runtime: 720
    mem_mb: 16000
  # the reliability stage (rules/reliability.smk): the short fuzz run builds and runs the fuzz
  # targets, the kill test runs a whole config twice, the memory test measures resident memory
  # (a timing job): each takes a node
  reliability_fuzz:
    runtime: 60
    mem_mb: 8000
    slurm_extra: "'--exclusive'"
  reliability_kill:
    runtime: 90
    mem_mb: 8000
    slurm_extra: "'--exclusive'"
  reliability_memory:
    runtime: 60
    mem_mb: 8000
    slurm_extra: "'--exclusive'"
  # the peers (rules/peers.smk): each timing job runs every peer and renderer round after round,
  # a timing job; the builds compile small programs; the reference frames take every core
  peers_time:
    runtime: 720
    mem_mb: 16000
    slurm_extra: "'--exclusive'"
  peers_build_authors:
    runtime: 20
    mem_mb: 2000
  peers_build_zsweep_orig:
    runtime: 20
    mem_mb: 2000
  peers_inputs:
    runtime: 20
    mem_mb: 8000
  peers_reference:
    runtime: 240
    mem_mb: 8000
  # stage tables (rules/tables.smk)
  table_7_1:
    runtime: 10
    mem_mb: 1000
  # stage paper (rules/paper.smk): LaTeX runs several times
  paper_numbers:
    runtime: 10
    mem_mb: 1000
  paper:
    runtime: 20
    mem_mb: 2000
