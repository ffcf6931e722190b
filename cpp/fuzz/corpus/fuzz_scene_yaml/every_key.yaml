camera: {direction: [1, 0, 0], up: [0, 0, 1], zoom: 2, center: [0.5, 0.5, 0.5]}
image: {width: 5, height: 3}
transfer_function: {points: [[0, 1, 0, 0, 0.5], [0.5, 0, 1, 0, 2], [0.5, 0, 0, 1, 4], [1, 1, 1, 1, 8]]}
scalar_range: [-1, 2]
length_unit: world
integrator: {name: psi, table_size: 8, lookup: nearest, split_at_breakpoints: true}
degenerate: {strategy: perturb, epsilon: 1e-6}
work_split: {mode: image-tiles, tile_size: 4}
visible_face_subset: {count: 3, max_crossings: 10}
quantize: truncate
threads: 2
zsweep_bands: 3
max_steps_per_ray: 50
background: [0.1, 0.2, 0.3]
