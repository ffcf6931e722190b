// One process's share of a frame that several processes render together (the distributed frame,
// cpp/src/distributed/): which of the frame's work items this process renders, and, for groups of
// visible faces, where their runs go instead of this process's compositor.
//
// The VF family (vfray, evfray, evfray-fast) takes a part through RendererOptions::part. A
// renderer given one does its frame set-up as always (transform, visible faces, their order, the
// tile bins), tells the part what its items are (Begin), and renders only the items Next() hands
// it, on one thread. The walk and the compositing are the family's own: with groups of visible
// faces every run is handed to the part (the process that owns the pixel composites it, in the
// run compositor's depth order); with image tiles this process composites its own tiles as in a
// threaded frame, and the part's owner collects the finished pixels after Render.
// Without a part (every other use) nothing changes.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "render/frame/run_compositor.h"
#include "render/frame/tile_bins.h"

namespace tetcast {

enum class WorkItemKind {
  kVisibleFaceGroups,  // item g: the visible faces [g * FacesPerGroup(), (g + 1) * FacesPerGroup()) in frame order
  kImageTiles,         // item t: tile t of the frame's TileBins, every visible face overlapping it
};

class FramePart : public RunSink {
 public:
  // Visible faces per group item: small enough that a few thousand groups balance hundreds of
  // processes, large enough that asking for the next one costs little next to rendering it.
  static constexpr std::size_t kFacesPerGroup = 16;

  // Once per frame, before the first Next(): what the items are and how many.
  virtual void Begin(WorkItemKind kind, std::size_t items) = 0;
  // The next item this process renders, or nothing when it has none left. Called again at the
  // end of each item, so the time between two calls is that item's cost.
  virtual std::optional<std::size_t> Next() = 0;
};

// Renders the items of `part` among groups of the frame's n visible faces: face(i) for every
// visible face i of each item handed out.
template <typename Face>
void RenderGroupsOfPart(FramePart& part, std::size_t n, Face face) {
  constexpr std::size_t g = FramePart::kFacesPerGroup;
  part.Begin(WorkItemKind::kVisibleFaceGroups, (n + g - 1) / g);
  while (const std::optional<std::size_t> item = part.Next())
    for (std::size_t i = *item * g; i < std::min(n, (*item + 1) * g); ++i) face(i);
}

// Renders the items of `part` among the tiles of `bins`: visit(face, rect) for each face of each
// tile handed out, in the bins' order (as ForEachTileFace does on one worker).
template <typename Visit>
void RenderTilesOfPart(FramePart& part, const TileBins& bins, Visit visit) {
  part.Begin(WorkItemKind::kImageTiles, bins.NumTiles());
  while (const std::optional<std::size_t> tile = part.Next()) {
    const TileRect rect = bins.Rect(*tile);
    for (const uint32_t face : bins.Faces(*tile)) visit(face, rect);
  }
}

}  // namespace tetcast
