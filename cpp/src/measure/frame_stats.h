// What happened during a frame: counts of rays, steps and events, by kind.
#pragma once

#include <cstdint>
#include <map>
#include <string>

namespace tetcast {

// Cache-line aligned: renderers keep one per worker side by side in a vector, counting at every
// step, and two workers' counters must not share a line.
struct alignas(64) FrameStats {
  uint64_t rays = 0;              // pixels whose ray entered the mesh at least once
  uint64_t face_crossings = 0;    // segments integrated (one per cell a ray crosses): "tet steps"
  uint64_t boundary_entries = 0;  // entries into the mesh through a boundary face
  uint64_t reentries = 0;         // entries after the first on the same ray
  uint64_t rays_lost = 0;         // rays abandoned before leaving the mesh (no exit, step bound)
  uint64_t early_terminations = 0;
  // Degenerate events by kind, e.g. "vertex", "edge", "no_exit", "useset_resolved", "perturbed".
  std::map<std::string, uint64_t> degenerate;
  // Algorithm-specific counters, e.g. "faces_computed", "faces_reused", "list_entries".
  std::map<std::string, uint64_t> counters;

  uint64_t DegenerateTotal() const {
    uint64_t t = 0;
    for (const auto& [k, v] : degenerate) t += v;
    return t;
  }
  void Merge(const FrameStats& o);
  // Adds n to a kind of `degenerate` or `counters` only if n is not zero, so that a frame lists
  // the kinds that happened.
  static void AddIfAny(std::map<std::string, uint64_t>& kinds, const char* kind, uint64_t n) {
    if (n) kinds[kind] += n;
  }
};

}  // namespace tetcast
