#include "render/frame/registry.h"

#include "core/error.h"

namespace tetcast {

// Each renderer's file defines its factory; the list below is the whole registry, in the order
// the tables show them.
std::unique_ptr<Renderer> MakeReferenceRenderer(const RendererOptions&);
std::unique_ptr<Renderer> MakeBunykRenderer(const RendererOptions&);
std::unique_ptr<Renderer> MakeMeRayRenderer(const RendererOptions&);
std::unique_ptr<Renderer> MakeEmeRayRenderer(const RendererOptions&);
std::unique_ptr<Renderer> MakeVfRayRenderer(const RendererOptions&);
std::unique_ptr<Renderer> MakeEvfRayRenderer(const RendererOptions&);
std::unique_ptr<Renderer> MakeEvfRayTesteRenderer(const RendererOptions&);
std::unique_ptr<Renderer> MakeEvfRayFastRenderer(const RendererOptions&);
std::unique_ptr<Renderer> MakeZSweepRenderer(const RendererOptions&);

bool IsAvailable(const std::string& name) {
  for (const auto& r : Renderers())
    if (r.name == name) return r.make(RendererOptions{}) != nullptr;
  return false;
}

const std::vector<RendererInfo>& Renderers() {
  static const std::vector<RendererInfo> list = {
      {"reference", "exact ground truth: every cell a ray crosses, found by a spatial index, sorted by depth",
       false, MakeReferenceRenderer},
      {"bunyk", "Bunyk et al. 1997: all faces stored, per-pixel entry lists, nearest-plane exit", true,
       MakeBunykRenderer},
      {"meray", "ME-Ray (Pina et al.): Use-sets, faces created on first crossing and kept, pixel lists", true,
       MakeMeRayRenderer},
      {"emeray", "EME-Ray: ME-Ray without stored faces (parameters recomputed at every use)", true,
       MakeEmeRayRenderer},
      {"vfray", "VF-Ray (Ribeiro et al. 2007): visible-face driven, computedFaces cleared per visible face", true,
       MakeVfRayRenderer},
      {"evfray", "EVF-Ray (thesis ch. 6): conTet connectivity, opposite-vertex exit test, perturbation", true,
       MakeEvfRayRenderer},
      {"evfray-teste", "Teste (thesis ch. 8): EVF-Ray pinned to its entry tet, for the cache study (wrong image)",
       true, MakeEvfRayTesteRenderer},
      {"evfray-fast", "tuned EVF-Ray beyond the thesis: edge-function walk, XOR connectivity, Morton order", true,
       MakeEvfRayFastRenderer},
      {"zsweep", "ZSweep (Farias et al. 2000): cell projection by a front-to-back sweep over sorted vertices",
       true, MakeZSweepRenderer},
  };
  return list;
}

std::unique_ptr<Renderer> MakeRenderer(const std::string& name, const RendererOptions& options) {
  std::string known;
  for (const auto& r : Renderers()) {
    if (r.name == name) {
      auto renderer = r.make(options);
      if (!renderer) throw RefusedError("algorithm '" + name + "' is registered but not available in this build yet");
      return renderer;
    }
    known += (known.empty() ? "" : ", ") + r.name;
  }
  throw InputError("--algorithm", name, "unknown algorithm; known: " + known);
}

}  // namespace tetcast
