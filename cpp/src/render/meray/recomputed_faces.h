// EME-Ray's face source (thesis 4.1.3), for the family's walk (meray_walk.h) on either cell
// policy: no face is stored, a face's parameters are recomputed every time the exit test needs
// them, trading time for the memory of ME-Ray's created faces.
#pragma once

#include "measure/memory_ledger.h"
#include "render/frame/face_params.h"
#include "render/meray/meray_walk.h"

namespace tetcast {

template <typename Real>
struct RecomputedFaces {
  static constexpr const char* kName = "emeray";
  static constexpr bool kKeepsFaces = false;

  template <typename Cells>
  void Prepare(const Cells&, MemoryLedger&) {}
  void BeginFrame(int) {}
  template <typename Compute>
  FaceParams<Real> Get(uint32_t, int, int, FaceCounters& counters, Compute compute) {
    ++counters.computed;
    return compute();
  }
  void EndFrame(MemoryLedger&) const {}
};

}  // namespace tetcast
