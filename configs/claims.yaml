# The claims that configs/default.yaml cannot check (analysis/claims.py, CHECKED_BY): memory at
# 4096 and 8192 (claims 5, 8, 9, 10), the miss rates of VF-Ray and ME-Ray (claim 19) and the 32-face
# subset's computed-faces list (claim 31). Its claims table checks those and names
# configs/default.yaml for the rest; configs/thesis.yaml has all of it.
# Keys and their meaning: configs/schema/config.schema.yaml.
#
# What it runs:
#   - render: VF-Ray, Bunyk and ZSweep on blunt, post and spx2, every size of the thesis, one frame
#     each, for its memory ledger and peak RSS (the frame time is recorded but no claim here uses
#     it). A frame whose estimate exceeds render.memory_limit is refused before it allocates and
#     recorded with its estimate: the memory table marks it and the claims use the estimate, marked;
#   - valgrind: VF-Ray and ME-Ray under Callgrind at the chapter-8 sizes in the thesis's cache
#     geometry, whole volume: the frame's data-read miss rates (the miss_rates table);
#   - bench: EVF-Ray on the 32-face subset once per chapter-8 size, for its memory ledger (the
#     computed-faces list's peak); its time is not used.
# Cost, in CPU time of frames measured here: at 4096, VF-Ray and Bunyk about 50 s a frame on blunt
# and spx2, ZSweep about 7 minutes; at 8192, VF-Ray and Bunyk about four times that, while ZSweep is
# refused under 16G (its estimate on blunt is 34 GiB, 3.7 times its ledger at 4096) and costs
# nothing. Callgrind about 6 CPU-minutes a run at 512, four times that per size up. Hours in all:
# the Callgrind runs above 1024 dominate.
name: claims
data_dir: ../shared/datasets
results_dir: results
tetcast: build/bin/tetcast
strict: false
datasets: [blunt, post, spx2]
synthetic: []
algorithms: [vfray, bunyk, zsweep]
render:
  datasets: [blunt, post, spx2]
  sizes: [512, 1024, 2048, 4096, 8192]
  # This machine has 24 GiB shared with other work: what needs more is refused with its estimate.
  memory_limit: 16G
bench:
  algorithms: [evfray]
  datasets: [spx2]
  sizes: [512, 1024, 2048, 4096]
  subsets: [faces32]
  repetitions: 1
valgrind:
  dataset: spx2
  sizes: [512, 1024, 2048, 4096]
  algorithms: [vfray, meray]
  subsets: [whole]
  geometries: [thesis]
tables: [memory, miss_rates, claims]
