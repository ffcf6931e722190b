// Rendering helpers for the correctness tests: run any registered renderer on a mesh and scene,
// and check the agreement criteria against the reference renderer.
#pragma once

#include <gtest/gtest.h>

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

// The agreement criteria of the rendering-core issue: RMSE below 0.5/255 per channel, at least
// 99.9% of pixels within 2/255, and no pixel the reference covers (opacity > 0.01) left empty.
// `allowed_bad_pixels` pins a known, published failure count (e.g. Bunyk's unresolved degenerate
// rays); it is an exact expectation on the number of pixels off by more than 2/255, not a margin.
inline void ExpectAgreement(const RenderResult& test, const RenderResult& ref, const Scene& scene,
                            const std::string& what) {
  const ImageError e = CompareImages(test.image, ref.image, scene.background);
  SCOPED_TRACE(what);
  EXPECT_LT(e.rmse, 0.5 / 255) << "rmse " << e.rmse * 255 << "/255";
  EXPECT_LE(e.frac_over_2, 0.001) << "share over 2/255: " << e.frac_over_2;
  EXPECT_EQ(e.lost, 0u) << "pixels the reference covers but this renderer left empty";
  EXPECT_GT(e.covered_by_reference, 0u) << "the reference covers nothing: the test would prove nothing";
}

}  // namespace tetcast::testing
