// `emeray`: EME-Ray (Pina, Bentes and Farias; thesis 4.1.3): ME-Ray without stored faces. The walk,
// the preprocessing, the per-pixel entry lists and the degenerate-ray handling are ME-Ray's
// (render/meray/meray_walk.h); a face's parameters are recomputed every time the exit test needs them,
// trading time for the memory of ME-Ray's created faces. The per-pixel lists remain, so its
// memory still grows with the image.
#include "render/frame/by_cell_type.h"
#include "render/meray/meray_mixed.h"
#include "render/meray/meray_walk.h"

namespace tetcast {
namespace {

template <typename Real>
struct RecomputedFaces {
  static constexpr const char* kName = "emeray";
  static constexpr bool kKeepsFaces = false;

  void Prepare(const MeRayTopology&, MemoryLedger&) {}
  void BeginFrame(int) {}
  template <typename Compute>
  FaceParams<Real> Get(uint32_t, int, int, FaceCounters& counters, Compute compute) {
    ++counters.computed;
    return compute();
  }
  void EndFrame(MemoryLedger&) const {}
};

}  // namespace

std::unique_ptr<Renderer> MakeEmeRayRenderer(const RendererOptions& o) {
  // Meshes with hexahedra go to the same algorithm on facets (render/meray/meray_mixed_walk.h).
  return std::make_unique<ByCellType>("emeray", [o]() -> std::unique_ptr<Renderer> {
    if (o.precision == Precision::kDouble)
      return std::make_unique<MeRayFamilyRenderer<double, RecomputedFaces<double>>>(o);
    return std::make_unique<MeRayFamilyRenderer<float, RecomputedFaces<float>>>(o);
  }, [o] { return MakeEmeRayMixedRenderer(o); });
}

}  // namespace tetcast
