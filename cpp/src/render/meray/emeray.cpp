// `emeray`: EME-Ray (Pina, Bentes and Farias; thesis 4.1.3): ME-Ray without stored faces. The walk,
// the preprocessing, the per-pixel entry lists and the degenerate-ray handling are ME-Ray's
// (render/meray/meray_walk.h); a face's parameters are recomputed every time the exit test needs
// them (render/meray/recomputed_faces.h), trading time for the memory of ME-Ray's created faces.
// The per-pixel lists remain, so its memory still grows with the image. This file instantiates
// the walk for tetrahedral meshes; meray_mixed.cpp instantiates it for meshes with hexahedra.
#include "render/frame/by_cell_type.h"
#include "render/meray/meray_mixed.h"
#include "render/meray/meray_tet_cells.h"
#include "render/meray/meray_walk.h"
#include "render/meray/recomputed_faces.h"

namespace tetcast {
namespace {

// The face source as a type of this translation unit only, so that the walk's instantiation has
// internal linkage, as the tet walk always had (see meray.cpp).
template <typename Real>
struct TetFaces final : RecomputedFaces<Real> {};

}  // namespace

std::unique_ptr<Renderer> MakeEmeRayRenderer(const RendererOptions& o) {
  return std::make_unique<ByCellType>("emeray", [o]() -> std::unique_ptr<Renderer> {
    if (o.precision == Precision::kDouble)
      return std::make_unique<MeRayFamilyRenderer<double, MeRayTetCells<double>, TetFaces<double>>>(o);
    return std::make_unique<MeRayFamilyRenderer<float, MeRayTetCells<float>, TetFaces<float>>>(o);
  }, [o] { return MakeEmeRayMixedRenderer(o); });
}

}  // namespace tetcast
