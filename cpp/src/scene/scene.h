// A scene: everything about a frame except the mesh and the algorithm. Every renderer reads the
// same Scene and must make the same image up to its own approximations.
//
// Scenes are YAML files (configs/scenes/*.yaml, documented in docs/scenes.md). Unknown keys are
// errors, not silently ignored, so a typo cannot quietly change an experiment.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "scene/camera.h"
#include "scene/integrator_spec.h"
#include "scene/transfer_function.h"

namespace tetcast {

enum class Precision { kFloat, kDouble };
enum class LengthUnit { kWorld, kLongestEdge, kDiagonal };
enum class Quantize { kRound, kTruncate };

// How the VF family (vfray, evfray, evfray-fast) splits a frame between threads (thesis chapter 9).
// The other renderers split by image rows whatever this says.
enum class WorkSplit {
  kVisibleFaces,  // groups of visible faces handed out dynamically; workers may share a pixel
  kImageTiles,    // square tiles handed out dynamically; each visible face rasterized per tile
  // tetcast-mpi only: each process renders its own part of the partitioned mesh (its visible faces
  // in groups, as kVisibleFaces), and the runs of all parts are composited by depth. One process
  // refuses it (run/measured_frame.h).
  kMeshParts,
};
// How the processes of a distributed frame (tetcast-mpi, docs/cluster.md) get their work items.
// Threads always take theirs dynamically.
enum class WorkBalance {
  kStatic,   // equal counts, round robin: process r renders items r, r + P, r + 2P, ...
  kDynamic,  // each process takes the next item from a shared counter when it is done
};

// How a ray caster treats rays that hit a vertex or an edge (thesis figure 5.2).
enum class DegenerateStrategy {
  kDefault,  // the algorithm's published choice (Bunyk: none; ME-Ray, EME-Ray, VF-Ray: Use-set
             // search; EVF-Ray: perturbation)
  kNone,     // take the candidate face found, whatever it is
  kUseSet,   // search the cells around the vertex or edge that was hit
  kPerturb,  // move the ray by epsilon for that one step
};

struct Scene {
  std::string name = "default";  // file stem or preset name, recorded in the metrics
  std::string source;            // file it was read from
  CameraSpec camera;
  int width = 512, height = 512;
  std::array<double, 3> background{0, 0, 0};
  std::string tf_name = "rainbow";
  TransferFunction tf = TransferFunction::Preset("rainbow", "built-in");
  std::optional<std::array<double, 2>> scalar_range;  // default: the mesh's
  LengthUnit length_unit = LengthUnit::kDiagonal;
  double extinction_scale = 1.0;
  IntegratorSpec integrator;
  double termination_opacity = 0.998;  // 1 disables early ray termination
  Precision precision = Precision::kFloat;
  DegenerateStrategy degenerate = DegenerateStrategy::kDefault;
  double degenerate_epsilon = 0;     // barycentric; 0: the precision's default (render/frame/traversal.h)
  Quantize quantize = Quantize::kRound;
  int threads = 1;
  WorkSplit work_split = WorkSplit::kVisibleFaces;  // work_split.mode
  int tile_size = 32;                               // work_split.tile_size (pixels per side)
  WorkBalance work_balance = WorkBalance::kDynamic;  // work_split.balance (tetcast-mpi only)
  int zsweep_bands = 0;  // ZSweep only: horizontal bands of the image; 0: 1 on 1 thread, 4 per thread
  bool simd = true;      // simd: auto (evfray-fast's walk on AVX2 lanes where built) or off (one ray at a time)
  long max_steps_per_ray = 0;        // 0: automatic (a bound derived from the mesh size)
  int face_subset = 0;               // visible_face_subset.count (VF family; 0: all faces)
  long subset_max_crossings = 200;   // visible_face_subset.max_crossings
};

// Reads a scene from a YAML file, or by name from `scene_dir` (NAME -> scene_dir/NAME.yaml).
// `extends: OTHER` loads OTHER first and overrides it. Throws InputError naming the file and key.
// `overrides` are "key.sub=value" strings (value in YAML syntax) applied after the file, e.g.
// "precision=double", "integrator.name=psi", "camera.azimuth=30".
Scene LoadScene(const std::string& file_or_name, const std::string& scene_dir,
                const std::vector<std::string>& overrides = {});

// A scene from YAML text (tests, generated sweeps, the Python package's scene dicts); `name`
// stands in for the file in messages; `overrides` as for LoadScene.
Scene SceneFromYaml(const std::string& yaml, const std::string& name = "inline",
                    const std::string& scene_dir = "", const std::vector<std::string>& overrides = {});

// The scene a mesh is rendered with when none is given: the dataset's own
// (scene_dir/<mesh_name>.yaml, mesh_name as MeshName in measure/metrics.h makes it from a path)
// if there is one, else scene_dir/default.yaml.
std::string DefaultSceneFor(const std::string& mesh_name, const std::string& scene_dir);

// The directory holding the scene files: $TETCAST_SCENE_DIR, else configs/scenes found from the
// current directory or from the executable's location.
std::string DefaultSceneDir();

std::string ToString(Precision p);
std::string ToString(WorkSplit w);
std::string ToString(WorkBalance b);
std::string ToString(DegenerateStrategy d);
std::string ToString(LengthUnit u);

// World length that one "length unit" stands for, for this scene and mesh.
double LengthUnitInWorld(const Scene& scene, const Mesh& mesh);

}  // namespace tetcast
