# The generic default scene: used for any mesh without a scene of its own.
description: oblique orthographic view, rainbow transfer function, thesis integrator
camera:
  azimuth: 30
  elevation: 20
  framing: fit
  margin: 0.02
image: {width: 512, height: 512}
background: [0, 0, 0]
transfer_function: rainbow
length_unit: diagonal
extinction_scale: 1.0
integrator: thesis
termination_opacity: 0.998
precision: float
degenerate: default
