# The scene of the authors' public EVF-Ray CPU code (../shared/docs/PEER_SCENES.md), so that
# tetcast's images can be compared pixel for pixel with theirs and timed on the same work:
# bounding box centred and scaled by its largest half-extent, rays along +z with pixel centres on
# -1 and +1, segment length over the longest tet edge, four flat colour bands with extinction 0.2,
# partial pre-integration with a 512 x 512 Psi table read at the nearest entry, no early
# termination, channels truncated to 8 bits, black background.
description: the authors' EVF-Ray code's own scene
camera:
  direction: [0, 0, 1]
  up: [0, -1, 0]
  framing: peer
image: {width: 512, height: 512}
background: [0, 0, 0]
transfer_function: peer-vfray
length_unit: longest_edge
extinction_scale: 1
integrator: {name: psi, table_size: 512, lookup: nearest, split_at_breakpoints: false}
termination_opacity: 1
quantize: truncate
precision: float
degenerate: default
