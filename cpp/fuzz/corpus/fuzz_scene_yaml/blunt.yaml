# Blunt Fin (NASA): the default scene for results/meshes/blunt.tcm.
extends: default
description: blunt fin over the plate, seen from above the free stream
camera: {azimuth: 30, elevation: 20}
extinction_scale: 6
