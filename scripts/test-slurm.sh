#!/usr/bin/env bash
# make test-slurm: the SLURM profile tested with real sbatch jobs on a single-node SLURM cluster
# started on this machine (scripts/slurm-local.sh), then stopped again, also when a step fails.
#
#   1. the cluster: munged, slurmctld, slurmd, with SLURM_LOCAL_CPUS slots (default 8);
#   2. a local run of the CI config into SCRATCH/local (the reference), and meanwhile dry runs of
#      every workflow config with profiles/slurm: each job asks for runtime and memory, each timing
#      job (resource timing=1) for an exclusive node (scripts/check_slurm_run.py plan);
#   3. the same CI run through profiles/slurm into SCRATCH/slurm, every job an sbatch job;
#   4. SLURM's records of those jobs: all submitted jobs completed with exit 0, and every --exclusive
#      (timing) job had the node to itself (scripts/check_slurm_run.py jobs);
#   5. the two results directories hold the same results (analysis/results_equal.py says what
#      "same" means: the same files; meshes, images and arrays byte for byte; JSON and tables as data
#      without times, dates, commits and paths; Callgrind's counts within 5% or 256, since its
#      simulated caches see addresses that move with a job's environment; figures present);
#   6. where build/bin/tetcast-mpi was built: one distributed frame as a SLURM job of 2 tasks, its
#      MPI processes started by SLURM (srun --mpi=pmix), against the same frame from a local mpirun:
#      the same image byte for byte, and metrics that name 2 processes (docs/cluster.md).
#
# Both runs use the CI config cut down to one of its synthetic meshes, its smallest image sizes, the
# first of its face subsets and cache geometries, and the algorithms TEST_SLURM_ALGORITHMS (default
# "evfray"; tables that need others show them as missing, in both runs alike): on one node every
# timing job waits for the whole node, and each SLURM job costs several seconds of Snakemake
# start-up and status polling, so the number of timing jobs sets the wall time.
#
# Environment: TEST_SLURM_CONFIG (default configs/ci.yaml), TEST_SLURM_ALGORITHMS, SLURM_LOCAL_CPUS,
# SLURM_LOCAL_MEM_MB, TEST_SLURM_TIMEOUT (seconds for the SLURM run, default 600: only against a
# hang), TEST_SLURM_KEEP=1 keeps the scratch folder. Needs root, slurm-wlm and munge (scripts/debian-packages.txt) and build/bin/tetcast.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$repo"
py=$repo/.venv/bin/python
snakemake=$repo/.venv/bin/snakemake
config=${TEST_SLURM_CONFIG:-configs/ci.yaml}
algorithms=${TEST_SLURM_ALGORITHMS-evfray}
timeout_s=${TEST_SLURM_TIMEOUT:-600}
jobs_cores=$(nproc)
export SLURM_LOCAL_CPUS=${SLURM_LOCAL_CPUS:-8}
# The profile asks up to 16 GB for a Callgrind job (spx2 at 4096 pixels); the test node advertises
# enough that such jobs run side by side as on a real cluster (nothing enforces it here).
export SLURM_LOCAL_MEM_MB=${SLURM_LOCAL_MEM_MB:-65536}

say() { printf 'test-slurm: [%s] %s\n' "$(date +%T)" "$*"; }
die() { printf 'test-slurm: error: %s\n' "$*" >&2; exit 1; }

[[ $(id -u) -eq 0 ]] || die "needs root (the test cluster runs its daemons as root)"
[[ -x $snakemake ]] || die "$snakemake not found: run scripts/bootstrap.sh"
[[ -x build/bin/tetcast ]] || die "build/bin/tetcast not found: run make build"
[[ -f $config ]] || die "$config not found"

scratch=$(mktemp -d /tmp/tetcast-slurm.XXXXXX)
chmod 755 "$scratch"  # munged wants every folder above its socket searchable by all
cluster=$scratch/cluster
started=$(date +%s)

cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  if [[ -n ${local_pid:-} ]] && kill -0 "$local_pid" 2>/dev/null; then
    kill -TERM "$local_pid" 2>/dev/null || true
    wait "$local_pid" 2>/dev/null || true
  fi
  bash scripts/slurm-local.sh stop "$cluster" || rc=1
  if ((rc == 0)) && [[ ${TEST_SLURM_KEEP:-0} != 1 ]]; then
    rm -rf "$scratch"
  else
    say "kept $scratch (logs: slurm.log, local.log, cluster/log/)"
  fi
  say "$( ((rc == 0)) && echo passed || echo FAILED) in $(($(date +%s) - started)) s"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# Both runs use the same config: the CI config cut down to one synthetic mesh (the cache study's, if
# it has one), the smallest image size, one face subset and cache geometry, TEST_SLURM_ALGORITHMS
# and its first figure; every stage and every table still runs.
run_config=$scratch/config.yaml
"$py" - "$config" "$run_config" "$algorithms" <<'PY'
import sys, yaml
src, dst, algorithms = sys.argv[1], sys.argv[2], sys.argv[3].split()
c = yaml.safe_load(open(src, encoding="utf-8"))
synth = c.get("synthetic", [])
vg = (c.get("valgrind") or {}).get("dataset", "")
if synth:
    keep = vg.removeprefix("synth-") if vg.startswith("synth-") and vg.removeprefix("synth-") in synth else synth[0]
    c["synthetic"] = [keep]
for stage in ("render", "bench", "valgrind"):
    for key in ("sizes", "subsets", "geometries"):
        values = (c.get(stage) or {}).get(key)
        if values:
            c[stage][key] = [min(values)] if key == "sizes" else values[:1]
if c.get("figures"):
    c["figures"] = c["figures"][:1]  # one figure job covers the rule; each costs a SLURM job here
if algorithms:
    for section in (c, c.get("bench") or {}, c.get("valgrind") or {}):
        if section.get("algorithms"):
            section["algorithms"] = [a for a in section["algorithms"] if a in algorithms]
yaml.safe_dump(c, open(dst, "w", encoding="utf-8"), sort_keys=False)
PY
# Dates in PDF metadata and the like come from here, in both runs.
export SOURCE_DATE_EPOCH=${SOURCE_DATE_EPOCH:-$(git log -1 --format=%ct 2>/dev/null || date +%s)}

say "1/6 starting a single-node SLURM cluster in $cluster"
bash scripts/slurm-local.sh start "$cluster"
export SLURM_CONF=$cluster/slurm.conf

# The test's own settings on top of the profile: as many jobs at once as the node has slots, the
# first status check after 1 s instead of 20, a local file system (no latency to wait for), and the
# SLURM logs kept in the scratch folder. Resources, exclusivity and the status command are the
# profile's.
cluster_args=(--profile profiles/slurm --jobs "$SLURM_LOCAL_CPUS" --latency-wait 5
  --slurm-init-seconds-before-status-checks 1 --slurm-logdir "$scratch/slurm-logs"
  --slurm-keep-successful-logs)

# The reference run and the dry runs at the same time (neither is timed).
say "2/6 local run of $config, cut down ($run_config), into $scratch/local; meanwhile dry runs"
"$snakemake" --configfile "$run_config" --config results_dir="$scratch/local" --cores "$jobs_cores" \
  >"$scratch/local.log" 2>&1 &
local_pid=$!
for c in configs/*.yaml; do
  [[ $c == configs/datasets.yaml ]] && continue
  log=$scratch/plan-$(basename "$c" .yaml).log
  if ! "$snakemake" -n "${cluster_args[@]}" --configfile "$c" --config results_dir="$scratch/dry" >"$log" 2>&1; then
    tail -20 "$log" >&2
    die "dry run of $c with profiles/slurm failed (log: $log)"
  fi
  printf '  dry run of %s: ' "$c"
  "$py" scripts/check_slurm_run.py plan "$log"
done
if ! wait "$local_pid"; then
  tail -30 "$scratch/local.log" >&2
  die "the local run failed (log: $scratch/local.log)"
fi

say "3/6 the same run through profiles/slurm (real sbatch jobs) into $scratch/slurm"
if ! timeout -k 15 "$timeout_s" "$snakemake" "${cluster_args[@]}" --configfile "$run_config" \
  --config results_dir="$scratch/slurm" >"$scratch/slurm.log" 2>&1; then
  tail -40 "$scratch/slurm.log" >&2
  die "the SLURM run failed or took more than $timeout_s s (log: $scratch/slurm.log; daemons: $cluster/log/)"
fi

say "4/6 SLURM's records of the run"
"$py" scripts/check_slurm_run.py jobs "$scratch/slurm.log"

say "5/6 comparing the results of the two runs"
"$py" -m analysis.results_equal "$scratch/local" "$scratch/slurm"

if [[ -x build/bin/tetcast-mpi ]] && command -v mpirun >/dev/null; then
  say "6/6 a tetcast-mpi frame as a 2-task SLURM job (srun --mpi=pmix) against a local mpirun"
  frame=(render --algorithm evfray --mesh synth:cavity --size 72 --quiet --set work_split.tile_size=16)
  mpirun --allow-run-as-root --oversubscribe -np 2 build/bin/tetcast-mpi "${frame[@]}" --npy "$scratch/mpi-local.npy" \
    2>"$scratch/mpi-local.log" || { cat "$scratch/mpi-local.log" >&2; die "the local mpirun frame failed"; }
  timeout -k 5 120 srun --mpi=pmix -n 2 --overcommit build/bin/tetcast-mpi "${frame[@]}" \
    --npy "$scratch/mpi-slurm.npy" --metrics "$scratch/mpi-slurm.json" 2>"$scratch/mpi-slurm.log" ||
    { cat "$scratch/mpi-slurm.log" >&2; die "the SLURM job of tetcast-mpi failed"; }
  cmp -s "$scratch/mpi-local.npy" "$scratch/mpi-slurm.npy" || die "the SLURM job's image differs from mpirun's"
  "$py" -c 'import json, sys; d = json.load(open(sys.argv[1]))["distributed"]; sys.exit(d["processes"] != 2)' \
    "$scratch/mpi-slurm.json" || die "the SLURM job's metrics do not name 2 processes"
  printf '  the 2-task SLURM job and mpirun made the same image\n'
else
  say "6/6 skipped: no build/bin/tetcast-mpi or mpirun (Open MPI: libopenmpi-dev openmpi-bin)"
fi
