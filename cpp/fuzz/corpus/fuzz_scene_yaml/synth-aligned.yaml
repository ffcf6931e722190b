# For the synthetic `aligned` grid (6 x 6 x 6 unit cubes): seen exactly along -z with pixel
# centres on the bounding box corners, so that with 6k + 1 pixels rays pass through grid vertices
# and along edges and face diagonals: the degenerate-ray test case.
extends: default
description: axis-aligned grid seen along an axis, rays through vertices and edges
camera:
  direction: [0, 0, -1]
  up: [0, 1, 0]
  framing: peer
image: {width: 121, height: 121}
extinction_scale: 3
