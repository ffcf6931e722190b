// ME-Ray and EME-Ray on meshes with hexahedra: the family's walk (render/meray/meray_walk.h) and
// face sources instantiated with the mixed cell policy (render/meray/meray_mixed_cells.h). In a
// translation unit of their own, so that the tet instantiations (meray.cpp, emeray.cpp) compile
// exactly as they did alone.
#include "render/meray/created_faces.h"
#include "render/meray/meray_mixed.h"
#include "render/meray/meray_mixed_cells.h"
#include "render/meray/meray_walk.h"
#include "render/meray/recomputed_faces.h"

namespace tetcast {

std::unique_ptr<Renderer> MakeMeRayMixedRenderer(const RendererOptions& o) {
  if (o.precision == Precision::kDouble)
    return std::make_unique<MeRayFamilyRenderer<double, MeRayMixedCells<double>,
                                                CreatedFaces<double, MeRayMixedCells<double>>>>(o);
  return std::make_unique<MeRayFamilyRenderer<float, MeRayMixedCells<float>,
                                              CreatedFaces<float, MeRayMixedCells<float>>>>(o);
}

std::unique_ptr<Renderer> MakeEmeRayMixedRenderer(const RendererOptions& o) {
  if (o.precision == Precision::kDouble)
    return std::make_unique<MeRayFamilyRenderer<double, MeRayMixedCells<double>, RecomputedFaces<double>>>(o);
  return std::make_unique<MeRayFamilyRenderer<float, MeRayMixedCells<float>, RecomputedFaces<float>>>(o);
}

}  // namespace tetcast
