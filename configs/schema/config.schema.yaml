$schema: "https://json-schema.org/draft/2020-12/schema"
title: tetcast workflow configuration
description: >
  Validated by the Snakefile (snakemake.utils.validate), which also fills in the defaults below.
  Unknown keys are errors, so that a typo cannot silently fall back to a default. A stage that needs
  settings adds its keys here, with a description and a default.
type: object
additionalProperties: false
required: [name]
properties:
  name:
    description: the config's name, recorded as `config` in every result's provenance
    type: string
    pattern: "^[a-z0-9][a-z0-9_-]*$"
  data_dir:
    description: >
      directory holding the raw datasets, relative to the repository; overridden by the
      TETCAST_DATA_DIR environment variable and by `--config data_dir=...`
    type: string
    minLength: 1
    default: ../shared/datasets
  thesis_dir:
    description: directory with the thesis's tables as CSV (table_7_1_datasets.csv ...), relative to the repository
    type: string
    minLength: 1
    default: ../shared/thesis
  registry:
    description: the dataset registry, relative to the repository
    type: string
    minLength: 1
    default: configs/datasets.yaml
  results_dir:
    description: where outputs go, relative to the working directory
    type: string
    minLength: 1
    default: results
  tetcast:
    description: the tetcast binary, relative to the repository
    type: string
    minLength: 1
    default: build/bin/tetcast
  strict:
    description: >
      false: a dataset whose raw files are absent is skipped with a notice and the run goes on;
      true: that is an error. A checksum mismatch is an error either way.
    type: boolean
    default: false
  datasets:
    description: registry names of the datasets to prepare (see configs/datasets.yaml)
    type: array
    uniqueItems: true
    items: {type: string, pattern: "^[a-z][a-z0-9]*$"}
    default: []
  synthetic:
    description: synthetic meshes to write (names from `tetcast mesh synth --list`)
    type: array
    uniqueItems: true
    items: {type: string, pattern: "^[a-z][a-z0-9_]*$"}
    default: []
  tables:
    description: >
      tables to write under results/tables/ (CSV, Markdown, LaTeX each): table_7_1 by the "tables"
      stage, papi by the "papi" stage, the others by the "analysis" stage
    type: array
    uniqueItems: true
    items:
      enum: [table_7_1, table_7_2, table_7_3, table_7_4, table_7_5, table_8_1, table_8_2, table_8_3, evf_vs_teste,
             memory, miss_rates, papi, claims, image_error]
    default: []
  figures:
    description: figures to write under results/figures/ (PDF and PNG each), by the "analysis" stage
    type: array
    uniqueItems: true
    items: {enum: [fig_7_1, fig_7_2, fig_8_1, fig_8_2, fig_8_3, fig_8_4, fig_8_5, fig_8_6, fig_8_7, fig_time]}
    default: []
  algorithms:
    description: >
      renderers to measure (names of `tetcast algorithms`), in the order tables and figures show
      them; the stages use the ones they need (e.g. Table 7.2 needs vfray, meray, emeray, bunyk, zsweep)
    type: array
    uniqueItems: true
    items: {$ref: "#/$defs/algorithm"}
    default: []
  render:
    description: >
      stage "render": one `tetcast render` process per (algorithm, mesh, size), writing PNG, NPY and
      the metrics JSON (memory, counts, PAPI, frame time) under results/render/<scene>/
    type: object
    additionalProperties: false
    default: {}
    properties:
      datasets:
        description: >
          registry datasets to render (each must also be in `datasets`); an absent one (delta) is
          not rendered and its table rows are marked missing with the reason. Default: `datasets`.
        type: array
        uniqueItems: true
        items: {type: string, pattern: "^[a-z][a-z0-9]*$"}
      synthetic:
        description: also render every mesh of `synthetic` (tables show them only with analysis.synthetic_rows)
        type: boolean
        default: false
      sizes:
        description: square image sizes in pixels
        type: array
        uniqueItems: true
        items: {type: integer, minimum: 1, maximum: 65536}
        default: []
      scene:
        description: >
          scene of the measurements (tables 7.x, memory and time figures): "own" renders each mesh
          with its own scene (configs/scenes/<dataset>.yaml, else default.yaml), the views the
          thesis's tables use; any other value names one scene of configs/scenes for every mesh
          (e.g. peer-vfray, the authors' code's setup; docs/scenes.md)
        type: string
        pattern: "^[a-z0-9][a-z0-9_-]*$"
        default: own
      threads:
        description: worker threads of each measured frame (the thesis's runs are single-threaded)
        type: integer
        minimum: 1
        default: 1
      memory_limit:
        description: >
          `tetcast render --memory-limit` of each measured frame (e.g. 16G): a frame whose estimated
          bytes exceed it is refused before it allocates, and its JSON records the refusal with the
          estimate (the tables mark it; the memory claims use the estimate, marked as such); empty:
          tetcast's default (8 GiB or half of MemTotal)
        type: string
        pattern: "^(?:|[0-9.]+ ?[A-Za-z]*)$"
        default: ""
      figure:
        description: >
          the renderings of Figure 7.2: these datasets with their own scenes (configs/scenes/<dataset>.yaml)
          by one algorithm at one size; not timed
        type: object
        additionalProperties: false
        default: {}
        properties:
          algorithm: {$ref: "#/$defs/algorithm", default: evfray}
          size: {type: integer, minimum: 1, maximum: 65536, default: 1024}
          datasets:
            description: default the rendered datasets that are in the thesis
            type: array
            uniqueItems: true
            items: {type: string, pattern: "^[a-z][a-z0-9]*$"}
  bench:
    description: >
      stage "bench": `tetcast-bench` (Google Benchmark, frame time only) per (algorithm, mesh,
      size, subset) in its own process, `repetitions` frames, median and quartiles
    type: object
    additionalProperties: false
    default: {}
    properties:
      binary: {type: string, minLength: 1, default: build/bin/tetcast-bench, description: "relative to the repository"}
      repetitions: {type: integer, minimum: 1, default: 5}
      algorithms:
        description: default every algorithm of `algorithms` except reference
        type: array
        uniqueItems: true
        items: {$ref: "#/$defs/algorithm"}
      datasets:
        description: default render.datasets (the synthetic meshes are not benchmarked)
        type: array
        uniqueItems: true
        items: {type: string, pattern: "^[a-z][a-z0-9]*$"}
      sizes:
        description: default render.sizes
        type: array
        uniqueItems: true
        items: {type: integer, minimum: 1, maximum: 65536}
      subsets:
        description: >
          whole: the whole volume; faces32: the thesis's 32-face subset (evfray and evfray-teste
          only, for Figure 8.6's time over the subset); other algorithms always run whole
        type: array
        uniqueItems: true
        items: {enum: [whole, faces32]}
        default: [whole]
      max_size:
        description: >
          per-algorithm largest benchmarked size (e.g. {reference: 512}): larger cases are left out
          and marked missing with the reason, to keep a run within its time budget
        type: object
        additionalProperties: {type: integer, minimum: 1}
        default: {}
  valgrind:
    description: >
      stage "valgrind" (thesis chapter 8): Callgrind with cache and branch simulation of the
      cache-study build, one run per (algorithm, size, subset, cache geometry), each giving both the
      frame's ("kernel") and the whole program's ("Main") costs per function
    type: object
    additionalProperties: false
    default: {}
    properties:
      binary: {type: string, minLength: 1, default: build-cachestudy/bin/tetcast, description: "the cache-study build, relative to the repository"}
      dataset:
        description: the mesh of the cache study (the thesis's SPX2 is our spx2); a registry dataset or synth-NAME
        type: string
        pattern: "^(?:[a-z][a-z0-9]*|synth-[a-z][a-z0-9_]*)$"
        default: spx2
      sizes:
        type: array
        uniqueItems: true
        items: {type: integer, minimum: 1, maximum: 65536}
        default: []
      algorithms:
        description: >
          evfray and evfray-teste give the thesis's functions (Tables 8.2, 8.3, the EVF-Ray/Teste
          difference); vfray and meray only the frame's and the program's totals (whole volume), for
          the miss rates of section 7.4 (the miss_rates table)
        type: array
        uniqueItems: true
        items: {enum: [evfray, evfray-teste, vfray, meray]}
        default: [evfray, evfray-teste]
      subsets:
        description: >
          whole: every visible face; faces32: the thesis's 32 visible faces whose rays cross at most
          200 faces (visible_face_subset = {count: 32, max_crossings: 200})
        type: array
        uniqueItems: true
        items: {enum: [whole, faces32]}
        default: [whole, faces32]
      geometries:
        description: >
          thesis: the Core 2 Duo of chapter 8 (I1, D1 32 KiB 8-way, LL 4 MiB 16-way, 64 B lines);
          host: Valgrind's own choice for this machine's caches (its desc: lines are recorded)
        type: array
        uniqueItems: true
        items: {enum: [thesis, host]}
        default: [thesis, host]
      skip:
        description: >
          cases left out to keep a run within its time budget, as "algorithm/subset/geometry"
          (e.g. evfray-teste/faces32/host); each is marked missing with this reason in the tables
        type: array
        uniqueItems: true
        items: {type: string, pattern: "^(evfray|evfray-teste|vfray|meray)/(whole|faces32)/(thesis|host)$"}
        default: []
      crosscheck_size:
        description: >
          if set, also run EVF-Ray at this size with collection limited to the frame by tetcast's
          own switch (--collect-atstart=no) and check that the frame of the one-run method has
          exactly its costs (results/valgrind/crosscheck.csv); 0 disables
        type: integer
        minimum: 0
        default: 0
  analysis:
    description: settings of the tables and figures
    type: object
    additionalProperties: false
    default: {}
    properties:
      synthetic_rows:
        description: tables 7.2-7.5 also get rows for the synthetic meshes (the CI config has nothing else)
        type: boolean
        default: false
      budget_note:
        description: what this config left out to keep within its time budget, repeated in the tables' notes
        type: string
        default: ""
  accuracy:
    description: >
      stage "accuracy" (analysis/accuracy.py): every algorithm with every option on every mesh, image
      error against the exact reference (linear integrator, no early termination), median frame
      time and bytes, into tables/accuracy.{csv,md,tex} and figures/accuracy_pareto.{pdf,png}
    type: object
    additionalProperties: false
    default: {}
    properties:
      datasets:
        description: meshes to measure; a dataset of `datasets` or synth-NAME with NAME in `synthetic`
        type: array
        uniqueItems: true
        items: {type: string, pattern: "^(?:[a-z][a-z0-9]*|synth-[a-z][a-z0-9_]*)$"}
        default: []
      algorithms:
        description: renderers to measure (not reference, which they are measured against)
        type: array
        uniqueItems: true
        items: {$ref: "#/$defs/algorithm"}
        default: []
      size: {type: integer, minimum: 1, maximum: 65536, default: 512, description: square image size}
      repetitions: {type: integer, minimum: 1, default: 3, description: "processes per run; the frame time is their median"}
      scene:
        description: scene of every run; empty for each mesh's own (configs/scenes/<mesh>.yaml, else default)
        type: string
        pattern: "^(?:|[a-z0-9][a-z0-9_-]*)$"
        default: ""
      reference_threads: {type: integer, minimum: 0, default: 0, description: "threads of the references; 0: all cores"}
      budget_note: {type: string, default: "", description: what was left out to keep within the time budget}
      options:
        description: >
          named scene overrides (`tetcast render --set KEY=VALUE`), each run on the algorithms it
          lists (default every one); the first is usually {name: default, set: []}
        type: array
        items:
          type: object
          additionalProperties: false
          required: [name]
          properties:
            name: {type: string, pattern: "^[a-z0-9][a-z0-9_.-]*$"}
            set: {type: array, items: {type: string, pattern: "^[a-z_.]+=.+$"}, default: []}
            algorithms: {type: array, uniqueItems: true, items: {$ref: "#/$defs/algorithm"}}
        default: []
  reliability:
    description: >
      stage "reliability" (analysis/reliability.py): a short fuzz run, a config killed and resumed
      against a clean run, the memory estimate over the measured peak, into tables/reliability.{csv,md,tex};
      every part left out leaves the stage out
    type: object
    additionalProperties: false
    default: {}
    properties:
      fuzz_seconds:
        description: seconds per libFuzzer target (scripts/fuzz.sh, a clang build in build-fuzz/); 0 leaves it out
        type: integer
        minimum: 0
        default: 0
      kill_config:
        description: a workflow config to run clean and killed at several moments (analysis/kill_resume.py); empty leaves it out
        type: string
        default: ""
      memory:
        description: run the MemoryEstimatePeak test from the Release build (needs build/bin/tetcast_tests)
        type: boolean
        default: false
  stability:
    description: >
      stage "stability" (analysis/stability.py): `tetcast stability` once per precision, every
      case (cpp/src/stability/stability_cases.cpp) through every renderer, into tables/stability.{csv,md,tex}
    type: object
    additionalProperties: false
    default: {}
    properties:
      precisions:
        description: one run per precision; empty leaves the stage out
        type: array
        uniqueItems: true
        items: {enum: [float, double]}
        default: []
      algorithms:
        description: default every available renderer except reference
        type: array
        uniqueItems: true
        items: {$ref: "#/$defs/algorithm"}
        default: []
      memory_limit:
        description: "--memory-limit of the runs (e.g. 8G); empty: tetcast's default (8 GiB or half of MemTotal)"
        type: string
        pattern: "^(?:|[0-9.]+ ?[A-Za-z]*)$"
        default: ""
      skip_large:
        description: leave out the large cases (the 16384 x 16384 image)
        type: boolean
        default: false
  paper:
    description: >
      stage "paper" (rules/paper.smk): paper/tetcast.tex built with latexmk from this run's tables,
      figures and numbers (numbers.tex, by analysis/paper_numbers.py); needs TeX Live
      (scripts/debian-packages-paper.txt, installed by `make reproduce`)
    type: object
    additionalProperties: false
    default: {}
    properties:
      build:
        description: build the paper (off by default, so that the CI needs no TeX Live)
        type: boolean
        default: false
      dir:
        description: build directory, relative to the repository
        type: string
        minLength: 1
        default: paper/build

  performance:
    description: >
      stage "performance" (analysis/performance.py, `make performance`): every renderer on one scene,
      single and multi-thread: median frame time, tet steps per second, Callgrind instructions per step,
      bytes, ratios to evfray and (from the peers stage of the same run) to the peers, into tables/performance.{csv,md,tex}
    type: object
    additionalProperties: false
    default: {}
    properties:
      datasets:
        description: datasets (or synth-NAME meshes) to measure; empty leaves the stage out
        type: array
        uniqueItems: true
        items: {type: string, pattern: "^[a-z][a-z0-9-]*$"}
        default: []
      sizes:
        type: array
        uniqueItems: true
        items: {type: integer, minimum: 1, maximum: 65536}
        default: []
      threads:
        type: array
        uniqueItems: true
        items: {type: integer, minimum: 1, maximum: 1024}
        default: [1]
      algorithms:
        type: array
        uniqueItems: true
        items: {$ref: "#/$defs/algorithm"}
        default: []
      tile_algorithms:
        description: renderers also timed with work_split image-tiles on every thread count above 1 (the VF family)
        type: array
        uniqueItems: true
        items: {enum: [vfray, evfray, evfray-fast]}
        default: []
      repetitions: {type: integer, minimum: 1, default: 5}
      scene: {type: string, minLength: 1, default: peer-vfray}
      binary: {type: string, minLength: 1, default: build/bin/tetcast-bench, description: "relative to the repository"}
      callgrind_size: {type: integer, minimum: 1, maximum: 65536, default: 256}
  scaling:
    description: >
      stage "scaling" (analysis/scaling/, `make scaling`): frame time and memory of each renderer as the
      mesh and the image grow, Callgrind's instructions and simulated misses a tet step, fitted exponents,
      into tables/scaling.{csv,md,tex}, tables/scaling_fits.{csv,md,tex} and figures/scaling.{pdf,png}
    type: object
    additionalProperties: false
    default: {}
    properties:
      algorithms:
        description: renderers measured; empty leaves the stage out
        type: array
        uniqueItems: true
        items: {$ref: "#/$defs/algorithm"}
        default: []
      meshes:
        description: the sweep against the mesh (datasets or synth-NAME meshes of `datasets`), each at mesh_size
        type: array
        uniqueItems: true
        items: {type: string, pattern: "^[a-z][a-z0-9-]*$"}
        default: []
      mesh_size: {type: integer, minimum: 1, maximum: 65536, default: 1024}
      image_meshes:
        description: the sweep against the image, each mesh at every size of sizes
        type: array
        uniqueItems: true
        items: {type: string, pattern: "^[a-z][a-z0-9-]*$"}
        default: []
      sizes:
        type: array
        uniqueItems: true
        items: {type: integer, minimum: 1, maximum: 65536}
        default: []
      threads: {type: integer, minimum: 1, maximum: 1024, default: 1}
      scene: {type: string, minLength: 1, default: peer-vfray}
      memory_limit:
        description: a frame estimated above this is refused before it allocates and its row says so (tetcast --memory-limit)
        type: string
        pattern: "^(?:|[0-9.]+ ?[A-Za-z]*)$"
        default: 16G
      max_size:
        description: per renderer, the largest image side run; larger cases are rows marked not run (the time budget)
        type: object
        additionalProperties: {type: integer, minimum: 1}
        default: {}
      extra:
        description: single frames beyond the two sweeps, e.g. the largest mesh at a large image
        type: array
        default: []
        items:
          type: object
          additionalProperties: false
          required: [mesh, size]
          properties:
            mesh: {type: string, pattern: "^[a-z][a-z0-9-]*$"}
            size: {type: integer, minimum: 1, maximum: 65536}
            algorithms:
              description: renderers of this frame (absent - the stage's algorithms)
              type: array
              uniqueItems: true
              items: {$ref: "#/$defs/algorithm"}
      callgrind:
        description: Callgrind with cache simulation (host geometry) on these meshes at one size, single thread
        type: object
        additionalProperties: false
        default: {}
        properties:
          meshes:
            type: array
            uniqueItems: true
            items: {type: string, pattern: "^[a-z][a-z0-9-]*$"}
            default: []
          size: {type: integer, minimum: 1, maximum: 65536, default: 256}
          algorithms:
            description: renderers run under Callgrind (empty - the stage's algorithms)
            type: array
            uniqueItems: true
            items: {$ref: "#/$defs/algorithm"}
            default: []
  cluster:
    description: >
      stage "cluster" (analysis/cluster.py, `make cluster`): the VF family's frame divided between MPI
      processes by tetcast-mpi (docs/cluster.md), every division and balance on each process count:
      frame time, speedup, efficiency, load imbalance, bytes sent, memory per process, into tables/cluster.{csv,md,tex}
    type: object
    additionalProperties: false
    default: {}
    properties:
      datasets:
        description: datasets to measure; empty leaves the stage out
        type: array
        uniqueItems: true
        items: {type: string, pattern: "^[a-z][a-z0-9-]*$"}
        default: []
      sizes:
        type: array
        uniqueItems: true
        items: {type: integer, minimum: 1, maximum: 65536}
        default: []
      algorithms:
        type: array
        uniqueItems: true
        items: {enum: [vfray, evfray, evfray-fast]}
        default: []
      processes:
        description: process counts (mpirun -np); 1 is the speedup's yardstick
        type: array
        uniqueItems: true
        items: {type: integer, minimum: 1, maximum: 1024}
        default: [1, 2, 4]
      modes:
        type: array
        uniqueItems: true
        items: {enum: [visible-faces, image-tiles, mesh-parts]}
        default: [visible-faces, image-tiles]
      balances:
        type: array
        uniqueItems: true
        items: {enum: [static, dynamic]}
        default: [static, dynamic]
      repetitions:
        description: rounds of every frame in a job; the table keeps the median
        type: integer
        minimum: 1
        default: 3
      tile_size:
        description: work_split.tile_size of the frames (image tiles, and the tiles of pixels each process owns)
        type: integer
        minimum: 1
        maximum: 4096
        default: 32
      binary:
        description: tetcast-mpi, relative to the repository
        type: string
        default: build/bin/tetcast-mpi
      mpirun_args:
        description: mpirun's options before -np (as root, and with more processes than cores)
        type: array
        items: {type: string}
        default: [--allow-run-as-root, --oversubscribe, --bind-to, none]
      model:
        description: >
          the model of many nodes (analysis/cluster_model.py, analysis/stages/cluster_model.py): every division
          and balance predicted for 1 to max_processes processes on a 10 Gb/s and a 100 Gb/s network from the
          measured one-process costs, checked against the measured points, into tables/cluster_model.{csv,md,tex},
          tables/cluster_capacity.{csv,md,tex} and figures/cluster_model.{pdf,png}
        type: object
        additionalProperties: false
        default: {}
        properties:
          enabled: {type: boolean, default: true}
          max_processes: {type: integer, minimum: 1, maximum: 1048576, default: 1024, description: "predicted up to this P (powers of two), one process a node"}
          node_memory_gib: {type: number, exclusiveMinimum: 0, default: 24, description: "a node's memory, for the object-space division's largest mesh"}
  peers:
    description: >
      stage "peers" (analysis/peers/, `make peers`): the authors' EVF-Ray code and VTK's mappers timed beside
      tetcast's renderers in the same jobs, round after round, on the same scene, images compared, into
      tables/peers.{csv,md,tex} and figures/peers.{pdf,png}; a peer that is absent is skipped with a notice
    type: object
    additionalProperties: false
    default: {}
    properties:
      datasets:
        description: datasets (or synth-NAME meshes) to measure; empty leaves the stage out
        type: array
        uniqueItems: true
        items: {type: string, pattern: "^[a-z][a-z0-9-]*$"}
        default: []
      sizes:
        type: array
        uniqueItems: true
        items: {type: integer, minimum: 2, maximum: 16384}
        default: []
      threads:
        type: array
        uniqueItems: true
        items: {type: integer, minimum: 1, maximum: 1024}
        default: [1]
      renderers:
        description: >
          tetcast's renderers timed beside the peers (every peer row pairs with every renderer);
          evfray-fast@scalar is evfray-fast with simd off (its scalar walk)
        type: array
        uniqueItems: true
        items: {anyOf: [{$ref: "#/$defs/algorithm"}, {const: evfray-fast@scalar}]}
        default: [evfray-fast, evfray]
      rounds: {type: integer, minimum: 1, default: 5, description: "alternating rounds; a ratio is the median of the per-round ratios"}
      scene: {type: string, minLength: 1, default: peer-vfray}
      time_limit_s: {type: number, exclusiveMinimum: 0, default: 900, description: "wall seconds for one run of one participant"}
      strict: {type: boolean, description: "an unavailable peer is an error (default: the config's strict)"}
      authors:
        type: object
        additionalProperties: false
        default: {}
        properties:
          enabled: {type: boolean, default: true}
          source:
            description: >
              a checkout or bare git mirror of the authors' public code at the pinned commit (else the environment
              variable PEERS_AUTHORS_SOURCE, else a clone where the network allows)
            type: [string, "null"]
            default: null
          step_cap: {type: integer, minimum: 0, default: 0, description: "steps a ray may take in the authors' code (0: no cap, as in timed builds)"}
      vtk:
        type: object
        additionalProperties: false
        default: {}
        properties:
          enabled: {type: boolean, default: true}
          mappers:
            type: array
            uniqueItems: true
            items: {enum: [bunyk-preint, bunyk-linear, zsweep]}
            default: [bunyk-preint, bunyk-linear, zsweep]
          frames: {type: integer, minimum: 1, default: 3, description: "frames per round: the first (VTK builds its structures) and the later ones (median)"}
          frames_per_mapper:
            description: "per mapper, frames per round instead of `frames` (VTK's ZSweep takes minutes a frame)"
            type: object
            additionalProperties: {type: integer, minimum: 1}
            default: {}
          datasets:
            description: "per mapper, the only datasets it runs on (default: every dataset of the stage)"
            type: object
            additionalProperties: {type: array, items: {type: string}}
            default: {}
          sizes:
            description: "per mapper, the only sizes it runs at (default: every size of the stage)"
            type: object
            additionalProperties: {type: array, items: {type: integer, minimum: 2}}
            default: {}
          threads:
            description: "per mapper, the only thread counts it runs at (VTK's ZSweep is single-threaded)"
            type: object
            additionalProperties: {type: array, items: {type: integer, minimum: 1}}
            default: {}
      zsweep_orig:
        type: object
        additionalProperties: false
        default: {}
        properties:
          source: {type: [string, "null"], default: null, description: "a checkout or bare git mirror of the original ZSweep research code at its pinned commit (else $PEERS_ZSWEEP_SOURCE)"}

$defs:
  algorithm:
    enum: [reference, bunyk, meray, emeray, vfray, evfray, evfray-teste, evfray-fast, zsweep]
