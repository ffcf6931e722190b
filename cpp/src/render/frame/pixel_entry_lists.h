// Per-pixel lists of boundary-face entries in depth order (Bunyk, ME-Ray and EME-Ray): every
// visible (front-facing) boundary face is projected and, for each pixel it covers, an entry
// (face, depth at that pixel) is added to the pixel's list. Stored as one array of entries with
// an offset per pixel (compressed rows), built in two passes (count, fill) and sorted per pixel.
// Offsets are kept only for the footprint, the pixel rectangle the visible faces' projections can
// cover, so that a small or distant mesh in a large image costs little (and the frame loops visit
// only that rectangle).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/parallel.h"
#include "mesh/topology.h"
#include "render/frame/face_params.h"
#include "render/frame/face_raster.h"
#include "render/frame/frame_memory_model.h"
#include "render/frame/ray_accumulator.h"
#include "render/frame/renderer.h"
#include "integrate/segment_chain.h"

namespace tetcast {

template <typename Real>
struct PixelEntry {
  uint32_t face;  // boundary face id (in the renderer's own face numbering)
  Real z;         // depth of the face at this pixel
};

template <typename Real>
struct PixelEntryLists {
  // The footprint: pixels x0 .. x0 + w - 1, y0 .. y0 + h - 1 of the image (w = h = 0 when empty).
  int x0 = 0, y0 = 0, w = 0, h = 0;
  std::vector<uint32_t> offsets;  // w * h + 1, row-major over the footprint
  std::vector<PixelEntry<Real>> entries;
  std::size_t Bytes() const { return offsets.size() * sizeof(uint32_t) + entries.size() * sizeof(PixelEntry<Real>); }
  // The entries of image pixel (px, py) are entries[begin, end); empty outside the footprint.
  void Range(int px, int py, uint32_t& begin, uint32_t& end) const {
    const unsigned dx = static_cast<unsigned>(px - x0), dy = static_cast<unsigned>(py - y0);
    if (dx >= static_cast<unsigned>(w) || dy >= static_cast<unsigned>(h)) {
      begin = end = 0;
      return;
    }
    const std::size_t p = static_cast<std::size_t>(dy) * w + dx;
    begin = offsets[p], end = offsets[p + 1];
  }
};

// Calls trace(px, py, worker) for every pixel of the footprint (the only pixels that can have
// entries), with its rows handed out dynamically to `threads` workers (core/parallel.h). The
// renderers that walk the lists compute each pixel from the same inputs whichever worker takes
// it, so their images do not depend on the thread count.
template <typename Real, typename Trace>
void ForEachFootprintPixel(const PixelEntryLists<Real>& lists, int threads, Trace trace) {
  ParallelFor(static_cast<std::size_t>(lists.h), threads, [&](std::size_t row, int worker) {
    const int py = lists.y0 + static_cast<int>(row);
    for (int px = lists.x0; px < lists.x0 + lists.w; ++px) trace(px, py, worker);
  });
}

// The ray of pixel (px, py) through its entry list, as Bunyk, ME-Ray and EME-Ray trace it: from
// each entry the ray has not passed yet (deeper than the depth it reached, z_done), walk(entry,
// acc, chain, z_done) walks through the mesh until the ray leaves it, saturates or is lost
// (returns true if lost), integrating into acc; then the pixel is written. Counts rays,
// boundary entries, re-entries and lost rays. Forced inline: each renderer's walk compiles into
// its own TracePixel as it did when the loop was written there.
template <typename Real, typename Walk>
[[gnu::always_inline]] inline void TraceEntryList(const PixelEntryLists<Real>& lists, const FrameInput& frame,
                                                  Real tol_z, int px, int py, Image& image, FrameStats& st,
                                                  Walk&& walk) {
  uint32_t begin, end;
  lists.Range(px, py, begin, end);
  if (begin == end) return;
  ++st.rays;
  RayAccumulator acc;
  SegmentChain chain(frame.integrator);
  const double term = frame.scene.termination_opacity;
  Real z_done = -std::numeric_limits<Real>::infinity();  // depth the ray has reached
  bool lost = false, first = true;
  for (uint32_t e = begin; e < end && !acc.Done(term); ++e) {
    const PixelEntry<Real>& entry = lists.entries[e];
    if (entry.z < z_done - tol_z) continue;  // an entry the walk already passed
    ++st.boundary_entries;
    if (!first) ++st.reentries;
    first = false;
    if (walk(entry, acc, chain, z_done)) lost = true;
  }
  if (lost) ++st.rays_lost;
  image[static_cast<std::size_t>(py) * frame.view.width + px] = acc.ToPixel();
}

// Builds the lists for the visible faces. For face k: verts(k, ids, v) fills its 3 vertex ids and
// screen vertices; depth(k, px, py) gives its depth at a pixel. `faces` holds the face ids.
template <typename Real, typename VertsOf, typename DepthOf>
void BuildPixelEntryLists(const std::vector<uint32_t>& faces, int width, int height, VertsOf verts_of,
                          DepthOf depth_of, PixelEntryLists<Real>& out) {
  // The footprint: the faces' screen bounding box, a pixel wider each way (pixel centres on its
  // edge), clipped to the image.
  double lo_x = 1e300, hi_x = -1e300, lo_y = 1e300, hi_y = -1e300;
  for (uint32_t f : faces) {
    uint32_t id[3];
    const ScreenVertex<Real>* v[3];
    verts_of(f, id, v);
    for (const ScreenVertex<Real>* q : v) {
      lo_x = std::min(lo_x, static_cast<double>(q->x)), hi_x = std::max(hi_x, static_cast<double>(q->x));
      lo_y = std::min(lo_y, static_cast<double>(q->y)), hi_y = std::max(hi_y, static_cast<double>(q->y));
    }
  }
  auto clip = [](double v, int n) { return static_cast<int>(std::clamp(v, -1.0, static_cast<double>(n))); };
  const int x1 = clip(std::ceil(hi_x) + 1, width - 1), y1 = clip(std::ceil(hi_y) + 1, height - 1);
  out.x0 = clip(std::floor(lo_x) - 1, width), out.y0 = clip(std::floor(lo_y) - 1, height);
  out.x0 = std::max(out.x0, 0), out.y0 = std::max(out.y0, 0);
  out.w = faces.empty() || x1 < out.x0 ? 0 : x1 - out.x0 + 1;
  out.h = faces.empty() || y1 < out.y0 ? 0 : y1 - out.y0 + 1;
  if (out.w == 0 || out.h == 0) out.w = out.h = 0;
  const std::size_t npix = static_cast<std::size_t>(out.w) * out.h;
  out.offsets.assign(npix + 1, 0);
  auto raster = [&](uint32_t f, auto visit) {
    uint32_t id[3];
    const ScreenVertex<Real>* v[3];
    verts_of(f, id, v);
    RasterizeTriangle(*v[0], id[0], *v[1], id[1], *v[2], id[2], width, height, visit);
  };
  auto index = [&](int px, int py) {
    return static_cast<std::size_t>(py - out.y0) * out.w + static_cast<std::size_t>(px - out.x0);
  };
  // Count into offsets[p], prefix-sum to the end of each row, then fill backwards so that each
  // offset ends at the start of its row: no temporary per-pixel array.
  for (uint32_t f : faces) raster(f, [&](int px, int py) { ++out.offsets[index(px, py)]; });
  for (std::size_t i = 1; i < npix; ++i) out.offsets[i] += out.offsets[i - 1];
  out.offsets[npix] = npix ? out.offsets[npix - 1] : 0;
  out.entries.resize(out.offsets[npix]);
  for (uint32_t f : faces)
    raster(f, [&](int px, int py) { out.entries[--out.offsets[index(px, py)]] = {f, depth_of(f, px, py)}; });
  for (std::size_t p = 0; p < npix; ++p)
    std::sort(out.entries.begin() + out.offsets[p], out.entries.begin() + out.offsets[p + 1],
              [](const PixelEntry<Real>& a, const PixelEntry<Real>& b) { return a.z < b.z; });
}

// The lists' bytes in a frame, for the memory estimate: the offsets over the lists' footprint,
// plus the closing one. That footprint runs from floor(lo) - 1 to ceil(hi) + 1 on each axis, less
// than hi - lo + 5 pixels, while the measured footprint counts at least hi - lo - 1 pixel centres:
// up to 5 more columns and rows (a single tet at 512 x 512 had 4 more of each: with one more each
// way the estimate was 5 KiB below its lists). The entries of the visible boundary faces (entry
// faces: one per boundary layer a ray enters; two layers allowed for), never more than the front
// faces of all cells cover (the sum of their silhouettes: one tet's is about half its bounding
// rectangle).
template <typename Real>
std::size_t PixelEntryListsFrameBytes(const ScreenFootprint& f) {
  const double entries = std::min(2.0, std::max(f.depth_complexity, 0.0));
  const std::size_t offsets =
      f.footprint_pixels ? std::min(f.image_pixels, (f.footprint_width + 5) * (f.footprint_height + 5)) + 1 : 0;
  return BytesPerPixel(sizeof(uint32_t), offsets) + BytesPerPixel(entries * sizeof(PixelEntry<Real>), f.footprint_pixels);
}

}  // namespace tetcast
