// `meray`: ME-Ray (Pina, Bentes and Farias; thesis 4.1.2). The walk, the preprocessing and the
// degenerate-ray handling are shared with EME-Ray (render/meray/meray_walk.h); what is ME-Ray's own is
// its created faces (render/meray/created_faces.h): a face's parameters are computed the first
// time a ray crosses it and kept for the rest of the frame. This file instantiates the walk for
// tetrahedral meshes; meray_mixed.cpp instantiates it for meshes with hexahedra.
#include "render/frame/by_cell_type.h"
#include "render/meray/created_faces.h"
#include "render/meray/meray_mixed.h"
#include "render/meray/meray_tet_cells.h"
#include "render/meray/meray_walk.h"

namespace tetcast {
namespace {

// The face source as a type of this translation unit only, so that the walk's instantiation has
// internal linkage, as the tet walk always had: GCC optimizes a walk it knows every caller of
// differently from a comdat one (ME-Ray -1.4% instructions), and the thesis tables and the
// instruction gate measure the former.
template <typename Real>
struct TetFaces final : CreatedFaces<Real, MeRayTetCells<Real>> {};

}  // namespace

std::unique_ptr<Renderer> MakeMeRayRenderer(const RendererOptions& o) {
  return std::make_unique<ByCellType>("meray", [o]() -> std::unique_ptr<Renderer> {
    if (o.precision == Precision::kDouble)
      return std::make_unique<MeRayFamilyRenderer<double, MeRayTetCells<double>, TetFaces<double>>>(o);
    return std::make_unique<MeRayFamilyRenderer<float, MeRayTetCells<float>, TetFaces<float>>>(o);
  }, [o] { return MakeMeRayMixedRenderer(o); });
}

// ME-Ray's and EME-Ray's frame: the per-pixel entry lists (the faces ME-Ray creates are part of
// the bound on the structures sized by the mesh).
FrameBytes MeRayFrameBytes(const RendererOptions& o, const ScreenFootprint& f, const MemoryLedger& prepared) {
  return {MeshFrameBytes(prepared), o.precision == Precision::kDouble ? PixelEntryListsFrameBytes<double>(f)
                                                                       : PixelEntryListsFrameBytes<float>(f)};
}

}  // namespace tetcast
