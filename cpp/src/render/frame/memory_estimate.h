// Bytes a frame will need, estimated before the frame allocates anything, and the memory limit a
// request is refused above (exit code 3, "refused") instead of being killed by the kernel.
//
// The estimate is made after Renderer::Prepare, so the view-independent structures are known
// exactly (the ledger); the frame's part is modelled per renderer (the model its registry entry
// names, render/frame/frame_memory_model.h) from the sizes of its per-pixel
// records: the whole-image arrays (frame buffer, per-pixel offsets, flags, compositor depths,
// accumulators) times the image's pixels, plus the lists whose length grows with the covered
// pixels times the mesh's depth complexity (faces a ray crosses), both measured from the projected
// mesh. It is meant to be an upper bound of the tracked bytes plus the frame buffer, not far above
// them (cpp/tests/memory_estimate_test.cpp checks both on small frames).
#pragma once

#include <cstddef>
#include <string>

#include "measure/memory_ledger.h"
#include "mesh/mesh.h"
#include "render/frame/frame_memory_model.h"
#include "render/frame/renderer.h"

namespace tetcast {

ScreenFootprint MeasureFootprint(const Mesh& mesh, const View& view);

struct MemoryEstimate {
  std::size_t prepared = 0;      // the ledger after Prepare (exact)
  std::size_t frame_mesh = 0;    // per-frame structures sized by the mesh (visible faces, face parameters)
  std::size_t frame_pixels = 0;  // per-frame structures sized by the image or the covered pixels
  std::size_t framebuffer = 0;   // tetcast's float RGBA image
  std::size_t outputs = 0;       // buffers of the requested outputs (.npy, PNG)
  std::size_t Total() const { return prepared + frame_mesh + frame_pixels + framebuffer + outputs; }
  std::string Describe() const;  // "X GiB (prepared ..., per pixel ..., frame buffer ...)"
};

// `prepared`: the renderer's ledger after Prepare. `npy`/`png`: the outputs that will be written.
// Throws InputError for an algorithm the registry does not know.
MemoryEstimate EstimateFrameMemory(const std::string& algorithm, const RendererOptions& options,
                                   const MemoryLedger& prepared, const Mesh& mesh, const View& view, bool npy = false,
                                   bool png = false);

// The default limit: 8 GiB, or half the machine's MemTotal if that is smaller.
std::size_t DefaultMemoryLimit();

// "8G", "512M", "1.5GiB", "123456" (bytes). Throws InputError naming `what` for anything else.
std::size_t ParseByteSize(const std::string& text, const std::string& what);

// Throws RefusedError with the estimate and the limit when the estimate exceeds the limit.
void CheckMemoryLimit(const std::string& algorithm, const MemoryEstimate& estimate, std::size_t limit);

std::string FormatBytes(std::size_t bytes);

}  // namespace tetcast
