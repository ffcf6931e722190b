# `make peers PEERS_CONFIG=configs/peers-evfray.yaml`: the smallest run that still gives the
# same-run speed of the faithful `evfray` (and the tuned `evfray-fast`) against the authors' EVF-Ray
# code, on the three datasets and two sizes the authors timed, one thread, on their own scene.
# Only the authors' code runs beside tetcast (no VTK, no ZSweep): each round runs every participant
# once, in alternating order, so each ratio is a median over the rounds of one job. Nothing else of
# the workflow runs.
# Budget: about 15 minutes on an idle 2-core machine (the authors' frames take 0.5 to 5 s, evfray's
# a little less; 3 rounds of 6 cases, plus the authors' builds at 512 and 1024 on first use).
name: peers-evfray
data_dir: ../shared/datasets     # or set TETCAST_DATA_DIR
results_dir: results
tetcast: build/bin/tetcast
strict: false
datasets: [blunt, post, spx2]
synthetic: []
algorithms: []
tables: []
figures: []
peers:
  datasets: [blunt, post, spx2]
  sizes: [512, 1024]
  threads: [1]
  renderers: [evfray, evfray-fast]
  rounds: 3
  vtk:
    enabled: false
