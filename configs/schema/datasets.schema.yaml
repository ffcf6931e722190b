$schema: "https://json-schema.org/draft/2020-12/schema"
title: tetcast dataset registry (configs/datasets.yaml)
description: >
  One entry per dataset: what it is, the raw files it is built from (relative to the data directory,
  with their size and sha256), how tetcast turns them into a tetrahedral mesh, the counts that mesh
  must have, and where to get the raw files.
type: object
additionalProperties: false
required: [datasets]
properties:
  datasets:
    type: object
    propertyNames: {pattern: "^[a-z][a-z0-9]*$"}
    additionalProperties: {$ref: "#/$defs/dataset"}

$defs:
  count: {type: integer, minimum: 1}
  sha256: {type: string, pattern: "^[0-9a-f]{64}$"}
  raw_file:
    type: object
    additionalProperties: false
    required: [role, path, bytes, sha256]
    properties:
      role: {type: string, description: "what the file is to the build (grid, solution, mesh)"}
      path: {type: string, description: "relative to the data directory"}
      bytes: {$ref: "#/$defs/count"}
      sha256:
        description: "null when no reference copy was ever seen (then only the size is checked)"
        oneOf: [{$ref: "#/$defs/sha256"}, {type: "null"}]
  build:
    type: object
    required: [method]
    oneOf:
      - additionalProperties: false
        required: [method, grid, solution, scalar]
        properties:
          method: {const: plot3d}
          grid: {type: string, description: "role of the grid file"}
          solution: {type: string, description: "role of the solution file"}
          scalar: {type: string, description: "a `tetcast mesh plot3d --scalar` name"}
      - additionalProperties: false
        required: [method, input]
        properties:
          method: {const: convert}
          input: {type: string, description: "role of the mesh file"}
          scalar: {type: string, description: "VTK point array (default: the file's first)"}
      - additionalProperties: false
        required: [method, input]
        properties:
          method: {const: import}
          input: {type: string, description: "role of a mesh file in any format meshio reads (.vtu, .msh, .xdmf, .e, ...), imported by `tetcast mesh import` (needs the Python package)"}
          scalar: {type: string, description: "point array (default: the file's first)"}
      - additionalProperties: false
        required: [method, from, levels]
        properties:
          method: {const: refine}
          from: {type: string, description: "dataset whose mesh is refined"}
          levels: {type: integer, minimum: 1, maximum: 6}
  dataset:
    type: object
    additionalProperties: false
    required: [thesis_name, thesis_table_7_1, description, files, build, expected, get]
    properties:
      thesis_name:
        description: "the dataset's name in the thesis, null if the thesis does not use it"
        type: [string, "null"]
      thesis_table_7_1:
        description: "its row label in ../shared/thesis/table_7_1_datasets.csv, null if none"
        type: [string, "null"]
      description: {type: string}
      files:
        type: array
        minItems: 1
        items: {$ref: "#/$defs/raw_file"}
      build: {$ref: "#/$defs/build"}
      expected:
        description: "counts of the built mesh, verified when the data was collected"
        type: object
        additionalProperties: false
        required: [vertices, faces, tets, boundary_faces]
        properties:
          vertices: {$ref: "#/$defs/count"}
          faces: {$ref: "#/$defs/count"}
          tets: {$ref: "#/$defs/count"}
          boundary_faces: {$ref: "#/$defs/count"}
      get:
        description: "where someone without this machine's data directory gets the raw files"
        type: array
        minItems: 1
        items: {type: string}
      status:
        description: "a note printed when the raw files are absent (e.g. never obtained)"
        type: string
