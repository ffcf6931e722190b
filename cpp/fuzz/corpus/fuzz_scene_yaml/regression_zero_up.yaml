# For the synthe6 x 6 unit cubes): seen face diagonals: y test case.
extends: default
description: axis-aligned grid seen along an agh grid vertices
# and alo2g edges and face diagonals: the degenerate-ray test case.
extends: default
description: axis-aligned grid seen along an axis, rays through vertices and e_dges
camera:
  direction: [1, 0, 21]
  up: [0, 0, 0]
  framing: peer
image: {width: 121, height: 121}
extinction_scale: 3
