# tetcast. The two entry points (README.md, "Quick start"):
#   make reproduce   install what is missing, build the C++ (Release, build/), run the workflow
#   make test        build Release and ASan+UBSan (build-asan/), run every check
# Both install the Python package (python/tetcast/, `make python`) into .venv/.
# Both can be run again at any time: each step does only what is not done yet.
#
# Variables (make VAR=value ...):
#   CONFIG            workflow config for `reproduce` (default configs/default.yaml)
#   TETCAST_DATA_DIR  raw datasets (default ../shared/datasets); also read by the workflow itself
#   JOBS              parallel jobs for builds, tests and the workflow (default: number of cores)
#   PYTHON            interpreter the virtual environment is made from (default python3)

SHELL := /bin/bash
.SHELLFLAGS := -eu -o pipefail -c
.DEFAULT_GOAL := help

JOBS ?= $(shell nproc)
CONFIG ?= configs/default.yaml
DATA_DIR := $(abspath $(or $(TETCAST_DATA_DIR),../shared/datasets))

VENV := .venv
PY := $(VENV)/bin/python
SNAKEMAKE := $(VENV)/bin/snakemake
# Before a workflow run: the lock a killed run left is removed when no Snakemake runs here
# (scripts/unlock_stale.py), so that a run stopped by SIGKILL resumes with the same command.
UNLOCK_STALE := $(PY) scripts/unlock_stale.py $(SNAKEMAKE)

BUILD := build
BUILD_ASAN := build-asan
BUILD_CACHESTUDY := build-cachestudy
CMAKE_COMMON := -S cpp -G Ninja -DTETCAST_DATA_DIR=$(DATA_DIR)
# ASan+UBSan at -O1: fast enough to run every unit test, still precise stack traces.
# -g1 (line tables only): the sanitizers' reports still name file and line, and the build, the
# longest in `make test`, takes a third less time than with full debug information.
CMAKE_ASAN := -DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -g1" -DTETCAST_SANITIZE=ON -DTETCAST_APPS=OFF
SANITIZER_ENV := ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

# Every workflow config (configs/*.yaml except the dataset registry) is dry-run by `make test`.
WORKFLOW_CONFIGS := $(filter-out configs/datasets.yaml,$(wildcard configs/*.yaml))

# One step at a time (the builds are parallel inside), so that the output reads in order.
.NOTPARALLEL:

say = @printf '\n==> [%s] %s\n' "$$(date +%T)" "$(1)"

.PHONY: help reproduce test bootstrap build build-asan build-perfinject build-cachestudy test-cpp test-asan test-python \
        test-workflow test-fuzz fuzz-long test-perf perf-check perf-baseline bench clean accuracy hex bootstrap-paper \
        test-slurm python

help:
	@echo "make reproduce   install what is missing, build (Release), run the workflow ($(CONFIG))"
	@echo "make test        build Release + ASan/UBSan, run C++ tests, pytest, workflow checks, fuzz"
	@echo "parts: bootstrap build python build-asan test-cpp test-asan test-python test-workflow test-fuzz clean"
	@echo "make fuzz-long FUZZ_SECONDS=N   every fuzz target for N s, then results/tables/fuzz.{csv,md,tex}"

bootstrap:
	$(call say,bootstrap: Debian packages and the Python environment $(VENV)/)
	bash scripts/bootstrap.sh

# TeX Live for the paper (rules/paper.smk); only `make reproduce` needs it, not `make test`.
bootstrap-paper:
	$(call say,bootstrap-paper: TeX Live for the paper (scripts/debian-packages-paper.txt))
	bash scripts/bootstrap.sh scripts/debian-packages-paper.txt

build: bootstrap
	$(call say,build: C++ in Release into $(BUILD)/ (datasets for the tests: $(DATA_DIR)))
	cmake $(CMAKE_COMMON) -B $(BUILD) -DCMAKE_BUILD_TYPE=Release
	ninja -C $(BUILD) -j $(JOBS)

# The Python package tetcast (python/tetcast/ and its nanobind extension, cpp/python/) into .venv/,
# with the pinned build tools of requirements.txt (no build isolation: nothing is downloaded). It
# compiles tetcast_core again, position-independent, in build-python/, which is kept, so that
# installing again recompiles only what changed.
BUILD_PYTHON_FLAGS := $(if $(shell command -v ccache),-C cmake.define.CMAKE_CXX_COMPILER_LAUNCHER=ccache)
python: bootstrap
	$(call say,python: the tetcast Python package into $(VENV)/ (built in build-python/))
	CMAKE_BUILD_PARALLEL_LEVEL=$(JOBS) $(PY) -m pip install --quiet --disable-pip-version-check --no-build-isolation \
	  --no-deps $(BUILD_PYTHON_FLAGS) .

build-asan: bootstrap
	$(call say,build-asan: the unit tests with ASan+UBSan into $(BUILD_ASAN)/)
	cmake $(CMAKE_COMMON) -B $(BUILD_ASAN) $(CMAKE_ASAN)
	ninja -C $(BUILD_ASAN) -j $(JOBS) tetcast_tests

reproduce: build python build-cachestudy bootstrap-paper
	$(call say,reproduce: workflow with $(CONFIG) into results/)
	$(UNLOCK_STALE) --configfile $(CONFIG)
	$(SNAKEMAKE) --configfile $(CONFIG) --cores $(JOBS)
	@echo "reproduce: done; results are in results/ (see results/README.md)"

# Speed against accuracy: every renderer and option on blunt, post and spx2 against the exact
# reference -> results/tables/accuracy.{csv,md,tex}, results/figures/accuracy_pareto.{pdf,png}.
accuracy: build
	$(call say,accuracy: workflow with configs/accuracy.yaml into results/)
	$(UNLOCK_STALE) --configfile configs/accuracy.yaml
	$(SNAKEMAKE) --configfile configs/accuracy.yaml --cores $(JOBS)

# Hexahedral grids as they are against their 5-tet split (docs/hex.md): blunt, post and
# comb, each hex-capable renderer -> results/tables/hex.{csv,md,tex}.
hex: build
	$(call say,hex: analysis/hex_compare.py into results/)
	$(PY) -m analysis.hex_compare --tetcast $(BUILD)/bin/tetcast --data-dir $(DATA_DIR) --size 512

# test-slurm mostly waits (each SLURM job's start-up and Snakemake's status polls), so it runs beside
# the fuzz run and the perf gate, which keep both cores busy; its output goes to a log shown after.
test: build python build-asan build-perfinject build-cachestudy
	$(MAKE) --no-print-directory test-cpp test-asan test-python test-workflow
	@log=$$(mktemp /tmp/tetcast-test-slurm.XXXXXX); \
	printf '\n==> [%s] test-slurm: started beside test-fuzz and test-perf (its output: %s, shown when it ends)\n' \
	  "$$(date +%T)" "$$log"; \
	bash scripts/test-slurm.sh >"$$log" 2>&1 & slurm_pid=$$!; \
	status=0; $(MAKE) --no-print-directory test-fuzz test-perf || status=$$?; \
	slurm_status=0; wait $$slurm_pid || slurm_status=$$?; \
	printf '\n==> [%s] test-slurm: ended (exit %s); its output:\n' "$$(date +%T)" "$$slurm_status"; \
	cat "$$log"; rm -f "$$log"; \
	if [ $$status -ne 0 ] || [ $$slurm_status -ne 0 ]; then echo "test: a check failed (see above)"; exit 1; fi
	@echo "test: every check passed"

test-cpp:
	$(call say,test-cpp: C++ unit tests in the Release build)
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

# Under the sanitizers (about 10x slower) the tests on the real datasets are left to the Release run:
# the synthetic-mesh tests reach the same renderer code, and keep this step to a few minutes.
ASAN_EXCLUDE := Datasets\.|OnDatasets|Blunt|Spx2|OxygenPost|DatasetWith|SeamExit
test-asan:
	$(call say,test-asan: C++ unit tests under ASan+UBSan (not those on real datasets: $(ASAN_EXCLUDE)))
	$(SANITIZER_ENV) ctest --test-dir $(BUILD_ASAN) --output-on-failure -j $(JOBS) -E '$(ASAN_EXCLUDE)'

test-python:
	$(call say,test-python: pytest tests/python)
	TETCAST_PERFINJECT_BIN=$(abspath $(BUILD))/bin/tetcast-perfinject TETCAST_REQUIRE_PERF_SELFTEST=1 \
	  TETCAST_REQUIRE_PYTHON_PACKAGE=1 \
	  $(PY) -m pytest tests/python

# The cache-study build (thesis chapter 8): EVF-Ray's kernel steps as separate functions, -O2 -g1,
# for the Callgrind per-function tables; the optimised build/ stays unchanged.
build-cachestudy: bootstrap
	$(call say,build-cachestudy: the tetcast CLI with EVF-Ray split into the thesis's functions into $(BUILD_CACHESTUDY)/)
	cmake $(CMAKE_COMMON) -B $(BUILD_CACHESTUDY) -DCMAKE_BUILD_TYPE=Release -DTETCAST_CACHE_STUDY=ON -DTETCAST_TESTS=OFF
	ninja -C $(BUILD_CACHESTUDY) -j $(JOBS) tetcast

# The perf gate's self-test binary, in the Release build: the CLI with bunyk and the reference
# renderer recompiled so that TETCAST_INJECT_SLOWDOWN=N adds work per composited segment.
build-perfinject: build
	$(call say,build-perfinject: $(BUILD)/bin/tetcast-perfinject (an injectable slowdown in bunyk and reference))
	ninja -C $(BUILD) -j $(JOBS) tetcast-perfinject

# The CI performance gate (analysis/perf_gate.py): Callgrind instruction counts of every renderer
# on a small fixed workload against tests/perf/baseline.json; a rise of Ir beyond 2% fails.
perf-check test-perf: build
	$(call say,perf-check: instruction counts against tests/perf/baseline.json)
	TETCAST_DATA_DIR=$(DATA_DIR) $(PY) -m analysis.perf_gate check --tetcast $(BUILD)/bin/tetcast --jobs $(JOBS)

perf-baseline: build
	$(call say,perf-baseline: refresh tests/perf/baseline.json)
	TETCAST_DATA_DIR=$(DATA_DIR) $(PY) -m analysis.perf_gate baseline --tetcast $(BUILD)/bin/tetcast --jobs $(JOBS)

# Wall-time benchmarks (Google Benchmark) stored by commit, with a comparison between two commits:
#   make bench                 run the cases of configs/bench/cases.yaml into results/bench/<commit>/
#   make bench-compare A=c1 B=c2
bench: build
	$(call say,bench: Google Benchmark cases into results/bench/)
	TETCAST_DATA_DIR=$(DATA_DIR) $(PY) -m analysis.bench run --tetcast-bench $(BUILD)/bin/tetcast-bench

bench-compare:
	$(PY) -m analysis.bench compare $(A) $(B)

# The performance table: every renderer on the authors' scene, 1 and 2 threads, 512 and 1024,
# time (tetcast-bench medians), tet steps/s, Callgrind Ir per step, bytes, ratios to evfray and to the
# authors' code (configs/performance.yaml; long: see its budget note).
.PHONY: performance
performance: build bootstrap-peers
	$(call say,performance: configs/performance.yaml into results/tables/performance.csv/.md/.tex)
	$(UNLOCK_STALE) --configfile configs/performance.yaml
	$(SNAKEMAKE) --configfile configs/performance.yaml --cores $(JOBS) results/tables/performance.csv results/tables/performance_summary.csv

# How frame time and memory grow with the mesh (SPX and Blunt Fin refined up to 53 million tets) and
# the image (up to 16,384 pixels a side): configs/scaling.yaml (long: see its budget note).
.PHONY: scaling
scaling: build
	$(call say,scaling: configs/scaling.yaml into results/tables/scaling.csv/.md/.tex and results/figures/scaling.pdf)
	$(UNLOCK_STALE) --configfile configs/scaling.yaml
	$(SNAKEMAKE) --configfile configs/scaling.yaml --cores $(JOBS) results/tables/scaling.csv
# The cluster version (docs/cluster.md): the VF family's frame divided between MPI processes by
# tetcast-mpi, every division and balance on 1, 2 and 4 processes (configs/cluster.yaml), and the
# model of 1,024 nodes fed with those measurements (results/tables/cluster_model.*, cluster_capacity.*,
# results/figures/cluster_model.*).
.PHONY: cluster
cluster: build
	$(call say,cluster: configs/cluster.yaml into results/tables/cluster.csv/.md/.tex and the model of 1024 nodes)
	$(UNLOCK_STALE) --configfile configs/cluster.yaml
	$(SNAKEMAKE) --configfile configs/cluster.yaml --cores $(JOBS) results/tables/cluster.csv \
	    results/tables/cluster_model.csv

# The peers beside tetcast in the same run (the "peers" stage of PEERS_CONFIG): the authors' EVF-Ray
# code, from a checkout or mirror given as PEERS_AUTHORS_SOURCE=PATH (never part of this repository),
# and VTK's mappers (the vtk wheel of requirements-peers.txt, with the off-screen OpenGL packages of
# scripts/debian-packages-peers.txt, installed here). A peer that is absent is skipped with a notice.
PEERS_CONFIG ?= configs/performance.yaml
.PHONY: peers bootstrap-peers
bootstrap-peers: bootstrap
	$(call say,bootstrap-peers: the vtk wheel and off-screen OpenGL (requirements-peers.txt, scripts/debian-packages-peers.txt))
	bash scripts/bootstrap.sh scripts/debian-packages-peers.txt
	$(VENV)/bin/pip install --quiet -r requirements-peers.txt

peers: build bootstrap-peers
	$(call say,peers: the peers stage of $(PEERS_CONFIG) into results/tables/peers.csv/.md/.tex)
	$(UNLOCK_STALE) --configfile $(PEERS_CONFIG)
	$(SNAKEMAKE) --configfile $(PEERS_CONFIG) --cores $(JOBS) results/tables/peers.csv

# Lint, a dry run of every config and a real run of the CI config, each into an empty scratch results
# directory (so that the whole job graph is checked, and results/ is left alone); then the CI config
# again, killed with SIGKILL at three moments and resumed (analysis/kill_resume.py), against that run.
test-workflow:
	$(call say,test-workflow: snakemake --lint)
	$(SNAKEMAKE) --lint
	@scratch=$$(mktemp -d /tmp/tetcast-workflow-test.XXXXXX); \
	for c in $(WORKFLOW_CONFIGS); do \
	  printf '\n==> [%s] test-workflow: dry run of %s\n' "$$(date +%T)" "$$c"; \
	  $(SNAKEMAKE) -n --quiet rules --configfile "$$c" --config results_dir="$$scratch/dry" \
	    --cores $(JOBS); \
	done; \
	printf '\n==> [%s] test-workflow: real run of configs/ci.yaml into %s\n' "$$(date +%T)" "$$scratch/ci"; \
	$(SNAKEMAKE) --quiet rules --configfile configs/ci.yaml --config results_dir="$$scratch/ci" --cores $(JOBS); \
	test -n "$$(ls "$$scratch"/ci/meshes/*.info.json)"; \
	for f in tables/table_7_2.csv tables/table_8_2.csv tables/evf_vs_teste.csv tables/claims.csv \
	         tables/memory.csv tables/miss_rates.csv tables/peers.csv figures/fig_7_1.pdf figures/fig_8_1.png \
	         figures/peers.png; do \
	  test -s "$$scratch/ci/$$f" || { echo "test-workflow: the CI run made no $$f"; exit 1; }; \
	done; \
	printf '\n==> [%s] test-workflow: a finished run has nothing left to do\n' "$$(date +%T)"; \
	$(SNAKEMAKE) -n --configfile configs/ci.yaml --config results_dir="$$scratch/ci" --cores $(JOBS) 2>&1 \
	  | grep -q "Nothing to be done" || { echo "test-workflow: a second run of configs/ci.yaml would redo jobs"; exit 1; }; \
	printf '\n==> [%s] test-workflow: configs/ci.yaml killed with SIGKILL early, mid-Valgrind and during the tables, resumed each time\n' "$$(date +%T)"; \
	$(PY) -m analysis.kill_resume --config configs/ci.yaml --clean "$$scratch/ci" --results "$$scratch/killed" \
	  --cores $(JOBS) --snakemake $(SNAKEMAKE) --out "$$scratch/kill_resume.json"; \
	rm -rf "$$scratch"

# Every libFuzzer target of cpp/fuzz/ (the readers, the renderers against the reference, the scene
# reader) from its committed seeds, a few seconds each, in the clang+ASan+UBSan build build-fuzz/.
test-fuzz:
	$(call say,test-fuzz: short fuzz run of every target)
	FUZZ_SECONDS=8 bash scripts/fuzz.sh

# The same for as long as asked (FUZZ_SECONDS per target, default 600), then the table
# results/tables/fuzz.{csv,md,tex}: inputs executed, seconds, findings and coverage per target. The
# table is written also when a target finds something; the step then fails.
FUZZ_SECONDS ?= 600
fuzz-long: bootstrap
	$(call say,fuzz-long: every fuzz target for $(FUZZ_SECONDS) s, then results/tables/fuzz.{csv,md,tex})
	@status=0; FUZZ_SECONDS=$(FUZZ_SECONDS) FUZZ_SUMMARY=build-fuzz/summary.tsv bash scripts/fuzz.sh || status=$$?; \
	$(PY) -m analysis.fuzz_table --summary build-fuzz/summary.tsv --build build-fuzz \
	  --config "make fuzz-long FUZZ_SECONDS=$(FUZZ_SECONDS)" --out results/tables/fuzz; \
	exit $$status

# The SLURM profile with real sbatch jobs: a single-node cluster on this machine runs a cut-down CI
# config through profiles/slurm, and the results must equal a local run's (scripts/test-slurm.sh).
test-slurm: build
	$(call say,test-slurm: configs/ci.yaml through profiles/slurm on a single-node SLURM cluster)
	bash scripts/test-slurm.sh

clean:
	rm -rf $(BUILD) $(BUILD_ASAN) $(BUILD_CACHESTUDY) build-python build-fuzz
