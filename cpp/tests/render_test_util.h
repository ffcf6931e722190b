// Rendering helpers for the correctness tests: run any registered renderer on a mesh and scene,
// and check the agreement criteria against the reference renderer.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include "integrate/integrator.h"
#include "render/frame/image_compare.h"
#include "render/frame/registry.h"
#include "scene/scene.h"

namespace tetcast::testing {

struct RenderResult {
  Image image;
  FrameStats stats;
  MemoryLedger ledger;
};

// One frame of `renderer` (made by any factory) on the mesh and scene.
inline RenderResult RenderWith(Renderer& renderer, const Mesh& mesh, const Scene& scene) {
  const auto integrator = MakeIntegrator(scene.integrator, scene.tf, scene.source);
  renderer.Prepare(mesh);
  const FrameInput frame = MakeFrameInput(scene, mesh, *integrator);
  RenderResult r{Image(frame.view.width, frame.view.height), {}, {}};
  renderer.PrepareFrame(frame);
  renderer.Render(frame, r.image, r.stats);
  r.ledger = renderer.Memory();
  return r;
}

// One frame of the registry's renderer `algorithm`, with the scene's renderer options.
inline RenderResult RenderMesh(const std::string& algorithm, const Mesh& mesh, const Scene& scene) {
  return RenderWith(*MakeRenderer(algorithm, RendererOptions::FromScene(scene)), mesh, scene);
}

// Pixels with some channel off by more than 2/255 from the reference (composited over the
// background), counted exactly rather than recovered from the share CompareImages reports.
inline uint64_t PixelsOver2(const Image& test, const Image& ref, const std::array<double, 3>& bg) {
  uint64_t n = 0;
  for (std::size_t i = 0; i < test.size(); ++i) {
    const Pixel &a = test[i], &b = ref[i];
    const double ca[3] = {a.r + (1.0 - a.a) * bg[0], a.g + (1.0 - a.a) * bg[1], a.b + (1.0 - a.a) * bg[2]};
    const double cb[3] = {b.r + (1.0 - b.a) * bg[0], b.g + (1.0 - b.a) * bg[1], b.b + (1.0 - b.a) * bg[2]};
    bool over = false;
    for (int k = 0; k < 3; ++k) over = over || std::abs(ca[k] - cb[k]) > 2.0 / 255;  // as CompareImages
    n += over;
  }
  return n;
}

// The agreement criteria: RMSE below 0.5/255 per channel, at least 99.9% of pixels within 2/255,
// and no pixel the reference covers (opacity > 0.01) left empty; the reference must cover some
// pixel, or the comparison proves nothing.
//
// `allowed_bad_pixels` pins a known, published failure count (e.g. Bunyk's unresolved degenerate
// rays): it is an exact expectation on the number of pixels off by more than 2/255, not a margin.
// With a pinned count the RMSE and share criteria (which such a failure defeats by design) are
// replaced by that exact count; the lost pixels must then be at most the bad ones (a lost pixel is
// off by far more than 2/255), and the reference must still cover something.
inline void ExpectAgreement(const RenderResult& test, const RenderResult& ref, const Scene& scene,
                            const std::string& what, std::optional<uint64_t> allowed_bad_pixels = std::nullopt) {
  const ImageError e = CompareImages(test.image, ref.image, scene.background);
  SCOPED_TRACE(what);
  EXPECT_GT(e.covered_by_reference, 0u) << "the reference covers nothing: the test would prove nothing";
  const uint64_t bad = PixelsOver2(test.image, ref.image, scene.background);
  if (allowed_bad_pixels) {
    EXPECT_EQ(bad, *allowed_bad_pixels) << "pixels off by more than 2/255 (a pinned, published failure count)";
    EXPECT_LE(e.lost, bad) << "pixels the reference covers but this renderer left empty";
    return;
  }
  EXPECT_LT(e.rmse, 0.5 / 255) << "rmse " << e.rmse * 255 << "/255";
  EXPECT_LE(e.frac_over_2, 0.001) << "share over 2/255: " << e.frac_over_2 << " (" << bad << " pixels)";
  EXPECT_EQ(e.lost, 0u) << "pixels the reference covers but this renderer left empty";
}

}  // namespace tetcast::testing
