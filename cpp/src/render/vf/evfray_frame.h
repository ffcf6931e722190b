// What EVF-Ray (evfray.cpp) and Teste (evfray_teste.cpp) do around the kernel's traced frame
// (evfray_kernel.h): the preprocessing of a tetrahedral mesh, the visible-face subset of the
// thesis's 32-face study, and the end of a frame (the kernel's counts, the runs composited into
// the image, the memory report). Each renderer adds only how it traces a frame.
//
// Out of line on purpose: these run once per frame, and kept out of the renderers' translation
// units they leave GCC's inlining of the kernel's hot loop as it was (a shared base class that
// inlined them moved Teste's instruction count by +7.6% and EVF-Ray's by +1.9%).
#pragma once

#include <algorithm>

#include "render/frame/tets_only.h"
#include "render/vf/evfray_kernel.h"

namespace tetcast::evf {

template <typename Real>
[[gnu::noinline]] void PrepareTetKernel(Kernel<Real>& kernel, const Mesh& mesh, const RendererOptions& o,
                                        const char* name, MemoryLedger& ledger) {
  RefuseHexahedra(mesh, name,
                  "EVF-Ray's exit test (the entry tet's opposite vertex projected onto the entry face) "
                  "is tetrahedral by design");
  kernel.Prepare(mesh, o);
  kernel.ReportMemory(ledger);
}

// With a visible-face subset (the thesis's 32-face study), chooses it; before the timed frame.
template <typename Real>
[[gnu::noinline]] void SelectSubsetIfAsked(Kernel<Real>& kernel, const FrameInput& frame, const RendererOptions& o) {
  if (o.face_subset > 0) kernel.SelectSubset(frame, std::max(1, o.threads), o.face_subset, o.subset_max_crossings);
}

template <typename Real>
[[gnu::noinline]] void FinishTracedFrame(Kernel<Real>& kernel, RunOutput& out, const RendererOptions& o,
                                         const FrameInput& frame, Image& image, FrameStats& stats,
                                         MemoryLedger& ledger) {
  kernel.CollectStats(stats);
  if (o.face_subset > 0) stats.counters["subset_faces"] = kernel.SubsetSize();
  out.Finish(image, frame.scene.termination_opacity, stats, ledger);
  kernel.ReportMemory(ledger);
  kernel.ReportFrameMemory(ledger);
}

}  // namespace tetcast::evf
