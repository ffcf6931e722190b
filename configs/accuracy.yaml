# Speed against accuracy (`make accuracy`): every renderer and option on blunt, post and spx2 at
# 512 x 512, error against the exact reference, frame time and bytes -> results/tables/accuracy.csv
# and results/figures/accuracy_pareto.{pdf,png}. Keys: configs/schema/config.schema.yaml (accuracy).
#
# Cost: per dataset one reference per integrator (exact = linear, the scene's thesis, psi), each a
# few minutes at 512 on one core, then about 50 renderings x `repetitions`.
name: accuracy
results_dir: results
tetcast: build/bin/tetcast
strict: false
datasets: [blunt, post, spx2]
synthetic: []
tables: []
accuracy:
  datasets: [blunt, post, spx2]
  # evfray-fast resolves degenerate rays by symbolic perturbation only, so the degenerate options
  # below leave it out: its default row is its one strategy.
  algorithms: [bunyk, meray, emeray, vfray, evfray, evfray-fast, zsweep]
  size: 512
  repetitions: 3
  # Each option is the scene's defaults (float, thesis integrator, the algorithm's own degenerate
  # strategy, termination at opacity 0.998) with these overrides. `algorithms` limits an option to
  # the renderers it changes: ZSweep has no degenerate-ray strategy, and each ray caster's own
  # strategy (Bunyk: none; ME-Ray, EME-Ray, VF-Ray: Use-set; EVF-Ray: perturb) is its default row.
  options:
    - {name: default, set: []}
    - {name: double, set: [precision=double]}
    - {name: linear, set: [integrator=linear]}
    - {name: psi, set: [integrator=psi]}
    - {name: degenerate-none, set: [degenerate=none], algorithms: [meray, emeray, vfray, evfray]}
    - {name: useset, set: [degenerate=useset], algorithms: [bunyk, evfray]}
    - {name: perturb, set: [degenerate=perturb], algorithms: [bunyk, meray, emeray, vfray]}
    - name: perturb-1e-3
      set: [degenerate.strategy=perturb, degenerate.epsilon=1e-3]
      algorithms: [bunyk, meray, emeray, vfray, evfray]
    - {name: no-termination, set: [termination_opacity=1]}
    - {name: termination-0.95, set: [termination_opacity=0.95]}
# The stability table (tables/stability.*): every stability case through every renderer, in float
# and double; the 16384 x 16384 case runs where the memory estimate is within the limit.
stability:
  precisions: [float, double]
