// One scene rendered by every registered renderer and by the reference, each result checked:
// what the differential fuzz target (cpp/fuzz/fuzz_renderers.cpp) asks of every input, and what
// the unit tests ask of every seed it keeps (cpp/tests/fuzz_corpus_test.cpp).
//
// A renderer must finish without an exception, step through no more cells than its rays cross
// (stability/crossing_bound.h; a degenerate event it counts may add one step, and a degenerate ray,
// see below, may cross each cell at it twice: a walk that resolves a vertex or an edge can step
// into a cell the ray only touches, and back), and meet the agreement criteria of the registry tests against the
// reference (stability_cases.h MeetsAgreement; where the reference covers no pixel, the renderer
// must leave the image as clear) with no ray lost. A renderer whose registry entry says it takes
// no hexahedra must refuse a mesh with them, and one whose entry says it does must render it.
// `evfray-teste` draws a wrong image by design: it is checked for all of that but the image.
//
// Known failures are not findings, but they are counted and bounded pixel by pixel: every pixel
// off by more than 2/255 (or left empty) must be one of theirs, and anything else is a new kind of
// failure, a finding.
// - Degenerate rays: the pixel's ray passes within 1e-2 pixel of a projected cell edge (through a
//   vertex or an edge, or in a face plane seen edge-on), or through a nearly flat tet (volume below
//   a millionth of its longest edge cubed: collapsed points, squeezed layers).
//   Bunyk as published does not resolve these (ALGORITHMS.md); the others resolve them by
//   tolerances (Use-sets, perturbation, ZSweep's depth ties) that do not always pick the cells the
//   reference picks; the stability cases edge-on-faces, grazing and vertex-edge-rays are not
//   required to agree for the same reason. Rays lost are allowed up to the number of such pixels.
//   Bunyk also loses rays in slivers thinner than its float depths resolve (its exit test takes
//   only planes strictly beyond the entry): each of its lost rays may explain one more pixel.
// - Re-entering rays under early termination, VF family (vfray, evfray, evfray-fast): each run of
//   a ray (one per entry into the mesh) stops at the termination opacity on its own, and the runs
//   are then composited, so a ray that re-enters behind a run that had not terminated collects
//   more than the reference, which stops on the ray's total: at most 1 - termination_opacity.
// - Rays through a crack, Bunyk, ME-Ray and EME-Ray: where two boundary faces coincide inside the
//   mesh (a flat tet dropped from a Delaunay mesh, a layer squeezed to 1e-9 next to a cut cell),
//   a ray leaves the mesh and re-enters it at the same depth; the renderers that resume a ray
//   from its pixel's list of boundary entries get some of these pixels wrong (a finding of the
//   differential fuzzing, kept bounded to the pixels where two boundary faces are within 1e-7 of
//   the depth range of each other, until it is fixed).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mesh/mesh.h"
#include "render/frame/image_compare.h"
#include "scene/scene.h"

namespace tetcast {

enum class DifferentialOutcome {
  kAgrees,        // met every check
  kRefused,       // a tets-only renderer refused hexahedra, as its entry says
  kImageUnchecked,  // evfray-teste: finished within the crossing bound; its image is wrong by design
  kKnownFailure,  // a published algorithm's known failure, within its bound
  kFinding,       // anything else: a crash, an exception, a step beyond the bound, disagreement
};

std::string ToString(DifferentialOutcome o);

struct RendererCheck {
  std::string algorithm;
  DifferentialOutcome outcome = DifferentialOutcome::kFinding;
  std::string detail;  // what failed (findings) or what was allowed (known failures)
  uint64_t rays = 0, rays_lost = 0, face_crossings = 0, crossing_bound = 0, bad_pixels = 0;
  uint64_t degenerate_events = 0;  // FrameStats::DegenerateTotal: vertex, edge, Use-set, perturbed, ...
  ImageError error;
};

struct DifferentialResult {
  std::vector<RendererCheck> checks;  // one per registered renderer but the reference, in order
  uint64_t reference_covered = 0;     // pixels the reference covers (opacity above 0.01)
  // Pixels whose ray passes within a small margin of a projected cell edge, or through a tet of
  // (nearly) zero volume: the rays a published walk may not resolve.
  uint64_t degenerate_pixels = 0;
  uint64_t crack_pixels = 0;  // pixels whose ray meets two boundary faces at (nearly) one depth
  std::string reference_failure;      // non-empty: the reference itself failed (a finding)
  bool HasFinding() const;
  // One line per renderer: outcome, rays, lost, bad pixels, rmse, crossings against the bound.
  std::string Report() const;
};

// Renders `mesh` with `scene` by the reference and by every registered renderer available in
// this build, and checks each as described above.
DifferentialResult CheckRenderersAgainstReference(const Mesh& mesh, const Scene& scene);

}  // namespace tetcast
