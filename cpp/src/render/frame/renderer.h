// The interface every renderer implements, and what a frame gets as input.
//
// A renderer's life: construct with its options (precision, degenerate strategy, threads), then
// Prepare(mesh) once (view-independent preprocessing: the algorithm's own data structures), then
// Render(frame) for each frame (the view-dependent work: transform, visibility, sorting,
// projection, traversal, compositing). tetcast times the two separately; "frame time" in every
// table is Render alone.
#pragma once

#include <memory>
#include <string>

#include "core/image.h"
#include "core/progress.h"
#include "integrate/integrator.h"
#include "measure/frame_stats.h"
#include "measure/memory_ledger.h"
#include "measure/step_times.h"
#include "mesh/mesh.h"
#include "scene/camera.h"
#include "scene/scene.h"

namespace tetcast {

class FramePart;  // render/frame/frame_part.h

struct FrameInput {
  const Scene& scene;
  View view;
  const Integrator& integrator;
  double scalar_offset = 0;  // normalised scalar t = (s - scalar_offset) * scalar_scale
  double scalar_scale = 1;
  double length_scale = 1;   // length units per world unit (segment length = |dz| * length_scale)
  long max_steps_per_ray = 0;
  // Where the renderer counts its units of work done (visible faces, rows), for the progress line
  // of long frames; may be null. Counted per unit of many rays, never per ray.
  Progress* progress = nullptr;
};

// Builds the frame input for a scene and mesh (view, scalar normalisation, length unit, step
// bound). The integrator is passed in because it may own a table that outlives frames.
FrameInput MakeFrameInput(const Scene& scene, const Mesh& mesh, const Integrator& integrator);

// What the frame input takes from the whole mesh. A process that holds one part of a partitioned
// mesh (tetcast-mpi's mesh-parts) gets them from the partition's manifest, so that its view, scalar
// normalisation and length unit are those of the whole mesh, not of its part.
struct MeshFrameFacts {
  Bounds bounds;
  std::array<double, 2> scalar_range{0, 0};
  double longest_edge = 0;  // needed only for length_unit: longest-edge
  std::size_t cells = 0;
};
FrameInput MakeFrameInput(const Scene& scene, const MeshFrameFacts& mesh, const Integrator& integrator);

// Options fixed when a renderer is created.
struct RendererOptions {
  Precision precision = Precision::kFloat;
  DegenerateStrategy degenerate = DegenerateStrategy::kDefault;
  double degenerate_epsilon = 0;  // 0: the precision's default
  int threads = 1;
  WorkSplit work_split = WorkSplit::kVisibleFaces;  // VF family only: how threads share a frame
  int tile_size = 32;                               // pixels per tile side (kImageTiles)
  // VF family only: trace just this many visible faces whose rays cross at most
  // subset_max_crossings faces (the thesis's 32-face cache study); 0 traces every face.
  int face_subset = 0;
  long subset_max_crossings = 200;
  // ZSweep only: horizontal bands the image is swept in; 0: one for one thread, else 4 per thread.
  int zsweep_bands = 0;
  // evfray-fast only: walk 8 rays at once on AVX2 lanes where the build has AVX2 (scene key simd:
  // auto); false walks one ray at a time (simd: off), to measure one against the other.
  bool simd = true;
  // VF family only: this process's share of a frame divided between processes (frame_part.h); null
  // renders the whole frame. Not a scene key: the distributed frame sets it.
  FramePart* part = nullptr;
  static RendererOptions FromScene(const Scene& s) {
    return {s.precision,  s.degenerate, s.degenerate_epsilon, s.threads,           s.work_split,
            s.tile_size,  s.face_subset, s.subset_max_crossings, s.zsweep_bands, s.simd};
  }
};

class Renderer {
 public:
  virtual ~Renderer() = default;
  // The registry name ("bunyk", "evfray", ...).
  virtual std::string Name() const = 0;
  // View-independent preprocessing. The mesh must outlive the renderer.
  virtual void Prepare(const Mesh& mesh) = 0;
  // Untimed, view-dependent set-up that is not part of the algorithm's frame: only the diagnostic
  // Teste variant uses it (to record each pixel's crossing count from a normal EVF-Ray run).
  virtual void PrepareFrame(const FrameInput& /*frame*/) {}
  // One frame into `image` (already sized to the view and cleared).
  virtual void Render(const FrameInput& frame, Image& image, FrameStats& stats) = 0;
  // Bytes by data structure: view-independent ones after Prepare, per-frame peaks after Render.
  const MemoryLedger& Memory() const { return ledger_; }
  // The named steps of the last Prepare, for renderers that time them (empty otherwise).
  const StepTimes& PrepareSteps() const { return prepare_steps_; }

 protected:
  MemoryLedger ledger_;
  StepTimes prepare_steps_;
};

}  // namespace tetcast
