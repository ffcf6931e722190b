#include "measure/frame_stats.h"

namespace tetcast {

void FrameStats::Merge(const FrameStats& o) {
  rays += o.rays;
  face_crossings += o.face_crossings;
  boundary_entries += o.boundary_entries;
  reentries += o.reentries;
  rays_lost += o.rays_lost;
  early_terminations += o.early_terminations;
  for (const auto& [k, v] : o.degenerate) degenerate[k] += v;
  for (const auto& [k, v] : o.counters) counters[k] += v;
}

}  // namespace tetcast
