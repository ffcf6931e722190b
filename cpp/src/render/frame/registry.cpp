#include "render/frame/registry.h"

#include <algorithm>
#include <stdexcept>

#include "core/error.h"

namespace tetcast {

// Each renderer's folder defines its factory and its frame-memory model; the list below is the
// whole registry, in the order the tables show them.
std::unique_ptr<Renderer> MakeReferenceRenderer(const RendererOptions&);
std::unique_ptr<Renderer> MakeBunykRenderer(const RendererOptions&);
std::unique_ptr<Renderer> MakeMeRayRenderer(const RendererOptions&);
std::unique_ptr<Renderer> MakeEmeRayRenderer(const RendererOptions&);
std::unique_ptr<Renderer> MakeVfRayRenderer(const RendererOptions&);
std::unique_ptr<Renderer> MakeEvfRayRenderer(const RendererOptions&);
std::unique_ptr<Renderer> MakeEvfRayTesteRenderer(const RendererOptions&);
std::unique_ptr<Renderer> MakeEvfRayFastRenderer(const RendererOptions&);
std::unique_ptr<Renderer> MakeZSweepRenderer(const RendererOptions&);
FrameBytes ReferenceFrameBytes(const RendererOptions&, const ScreenFootprint&, const MemoryLedger&);
FrameBytes BunykFrameBytes(const RendererOptions&, const ScreenFootprint&, const MemoryLedger&);
FrameBytes MeRayFrameBytes(const RendererOptions&, const ScreenFootprint&, const MemoryLedger&);
FrameBytes VfRayFrameBytes(const RendererOptions&, const ScreenFootprint&, const MemoryLedger&);
FrameBytes EvfRayFrameBytes(const RendererOptions&, const ScreenFootprint&, const MemoryLedger&);
FrameBytes EvfRayTesteFrameBytes(const RendererOptions&, const ScreenFootprint&, const MemoryLedger&);
FrameBytes EvfRayFastFrameBytes(const RendererOptions&, const ScreenFootprint&, const MemoryLedger&);
FrameBytes ZSweepFrameBytes(const RendererOptions&, const ScreenFootprint&, const MemoryLedger&);

namespace {

std::vector<RendererInfo>& List() {
  static std::vector<RendererInfo> list = {
      {"reference", "exact ground truth: every cell a ray crosses, found by a spatial index, sorted by depth",
       false, MakeReferenceRenderer, ReferenceFrameBytes, true},
      {"bunyk", "Bunyk et al. 1997: all faces stored, per-pixel entry lists, nearest-plane exit", true,
       MakeBunykRenderer, BunykFrameBytes, false},
      {"meray", "ME-Ray (Pina et al.): Use-sets, faces created on first crossing and kept, pixel lists", true,
       MakeMeRayRenderer, MeRayFrameBytes, true},
      {"emeray", "EME-Ray: ME-Ray without stored faces (parameters recomputed at every use)", true,
       MakeEmeRayRenderer, MeRayFrameBytes, true},
      {"vfray", "VF-Ray (Ribeiro et al. 2007): visible-face driven, computedFaces cleared per visible face", true,
       MakeVfRayRenderer, VfRayFrameBytes, true},
      {"evfray", "EVF-Ray (thesis ch. 6): conTet connectivity, opposite-vertex exit test, perturbation", true,
       MakeEvfRayRenderer, EvfRayFrameBytes, false},
      {"evfray-teste", "Teste (thesis ch. 8): EVF-Ray pinned to its entry tet, for the cache study (wrong image)",
       true, MakeEvfRayTesteRenderer, EvfRayTesteFrameBytes, false},
      {"evfray-fast", "tuned EVF-Ray beyond the thesis: edge-function walk, XOR connectivity, Morton order", true,
       MakeEvfRayFastRenderer, EvfRayFastFrameBytes, false},
      {"zsweep", "ZSweep (Farias et al. 2000): cell projection by a front-to-back sweep over sorted vertices",
       true, MakeZSweepRenderer, ZSweepFrameBytes, true},
  };
  return list;
}

}  // namespace

const std::vector<RendererInfo>& Renderers() { return List(); }

const RendererInfo* FindRenderer(const std::string& name) {
  for (const auto& r : Renderers())
    if (r.name == name) return &r;
  return nullptr;
}

bool IsAvailable(const std::string& name) {
  const RendererInfo* r = FindRenderer(name);
  return r && r->make && r->make(RendererOptions{}) != nullptr;
}

const RendererInfo& RendererNamed(const std::string& name) {
  if (const RendererInfo* r = FindRenderer(name)) return *r;
  std::string known;
  for (const auto& r : Renderers()) known += (known.empty() ? "" : ", ") + r.name;
  throw InputError("--algorithm", name, "unknown algorithm; known: " + known);
}

std::unique_ptr<Renderer> MakeRenderer(const std::string& name, const RendererOptions& options) {
  const RendererInfo& r = RendererNamed(name);
  auto renderer = r.make ? r.make(options) : nullptr;
  if (!renderer) throw RefusedError("algorithm '" + name + "' is registered but not available in this build yet");
  return renderer;
}

ScopedRendererRegistration::ScopedRendererRegistration(RendererInfo info) : name_(info.name) {
  if (FindRenderer(name_)) throw std::logic_error("renderer '" + name_ + "' is registered already");
  List().push_back(std::move(info));
}

ScopedRendererRegistration::~ScopedRendererRegistration() {
  auto& list = List();
  list.erase(std::remove_if(list.begin(), list.end(), [&](const RendererInfo& r) { return r.name == name_; }),
             list.end());
}

}  // namespace tetcast
