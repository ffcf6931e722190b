// The registry entry is all the program needs of a renderer: a renderer registered from here,
// and nowhere else, is listed, made, rendered and estimated like the built-in ones.
#include <gtest/gtest.h>

#include <algorithm>

#include "core/error.h"
#include "mesh/structured_grid.h"
#include "mesh/synth.h"
#include "render/frame/memory_estimate.h"
#include "render_test_util.h"

namespace tetcast {
namespace {

// A toy renderer: every pixel inside the mesh's projected bounding rectangle gets the same grey,
// and one flag byte per pixel is its only per-frame structure.
class FlatRenderer final : public Renderer {
 public:
  std::string Name() const override { return "flat"; }
  void Prepare(const Mesh& mesh) override {
    mesh_ = &mesh;
    ledger_.Set("vertices", mesh.NumVertices() * sizeof(Vec3));
  }
  void Render(const FrameInput& frame, Image& image, FrameStats& stats) override {
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (const Vec3& p : mesh_->points) {
      const Vec3 s = frame.view.ToScreen(p);
      x0 = std::min(x0, s.x), x1 = std::max(x1, s.x), y0 = std::min(y0, s.y), y1 = std::max(y1, s.y);
    }
    for (int y = 0; y < image.height(); ++y)
      for (int x = 0; x < image.width(); ++x)
        if (x >= x0 && x <= x1 && y >= y0 && y <= y1) {
          image.At(x, y) = Pixel{0.25f, 0.25f, 0.25f, 0.5f};
          ++stats.rays;
        }
    ledger_.Set("ray_flags", image.size(), /*per_frame=*/true);
  }

 private:
  const Mesh* mesh_ = nullptr;
};

// Its frame-memory model: the flag byte per image pixel.
FrameBytes FlatFrameBytes(const RendererOptions&, const ScreenFootprint& f, const MemoryLedger&) {
  return {0, f.image_pixels};
}

RendererInfo FlatInfo() {
  return {"flat", "a toy: the mesh's bounding rectangle in grey", false,
          [](const RendererOptions&) -> std::unique_ptr<Renderer> { return std::make_unique<FlatRenderer>(); },
          FlatFrameBytes, false};
}

TEST(Registry, ARendererRegisteredByOneEntryIsListedMadeRenderedAndEstimated) {
  {
    const ScopedRendererRegistration flat(FlatInfo());
    const auto& list = Renderers();
    EXPECT_TRUE(std::any_of(list.begin(), list.end(), [](const RendererInfo& r) { return r.name == "flat"; }));
    EXPECT_TRUE(IsAvailable("flat"));

    const Mesh mesh = MakeSynthMesh("cavity");
    const Scene scene = SceneFromYaml("image: {width: 64, height: 48}\n");
    auto renderer = MakeRenderer("flat", RendererOptions::FromScene(scene));
    ASSERT_EQ(renderer->Name(), "flat");
    // Estimated as `tetcast render` does: after Prepare, before the frame.
    renderer->Prepare(mesh);
    const auto integrator = MakeIntegrator(scene.integrator, scene.tf, scene.source);
    const FrameInput input = MakeFrameInput(scene, mesh, *integrator);
    const MemoryEstimate e =
        EstimateFrameMemory("flat", RendererOptions::FromScene(scene), renderer->Memory(), mesh, input.view);
    EXPECT_EQ(e.prepared, mesh.NumVertices() * sizeof(Vec3));
    EXPECT_EQ(e.frame_pixels, 64u * 48u);

    const testing::RenderResult frame = testing::RenderWith(*renderer, mesh, scene);
    std::size_t grey = 0;
    for (std::size_t i = 0; i < frame.image.size(); ++i) grey += frame.image[i].a == 0.5f;
    EXPECT_GT(grey, 0u);
    EXPECT_EQ(grey, frame.stats.rays);
    EXPECT_EQ(e.Total(), frame.ledger.TotalPeak() + frame.image.Bytes());  // the model is exact here

    EXPECT_THROW({ ScopedRendererRegistration again(FlatInfo()); }, std::logic_error);
  }
  EXPECT_FALSE(IsAvailable("flat"));  // gone with its registration
  EXPECT_THROW(MakeRenderer("flat", RendererOptions{}), InputError);
}

// Every built-in entry is complete, and says truly whether its renderer renders hexahedra: those
// that say so render a small grid of hexes, the others refuse it.
TEST(Registry, EveryEntrySaysTrulyWhetherItRendersHexahedra) {
  StructuredGrid grid;
  grid.ni = grid.nj = grid.nk = 3;
  grid.source = "two-by-two-hexes";
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) {
        grid.points.push_back({i * 0.5, j * 0.5, k * 0.5});
        grid.scalars.push_back(0.25 * (i + j + k) / 3);
      }
  const Mesh hexes = HexahedralizeGrid(grid);
  ASSERT_EQ(hexes.NumHexes(), 8u);
  const Scene scene = SceneFromYaml("camera: {azimuth: 25, elevation: 35}\nimage: {width: 32, height: 32}\n");
  for (const RendererInfo& r : Renderers()) {
    SCOPED_TRACE(r.name);
    EXPECT_TRUE(static_cast<bool>(r.make));
    EXPECT_NE(r.frame_memory, nullptr);
    if (!IsAvailable(r.name)) continue;
    if (r.renders_hexahedra) {
      const testing::RenderResult frame = testing::RenderMesh(r.name, hexes, scene);
      EXPECT_GT(frame.stats.rays, 0u);
    } else {
      EXPECT_THROW(testing::RenderMesh(r.name, hexes, scene), RefusedError);
    }
  }
}

}  // namespace
}  // namespace tetcast
