// The differential fuzz target's seeds and findings (cpp/fuzz/corpus/fuzz_renderers/), replayed
// through the same decoder and check as cpp/fuzz/fuzz_renderers.cpp, so that every kept input is
// a regression test in every test build, with or without libFuzzer; and the check itself shown to
// fail on renderers that are wrong in the ways it looks for.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "mesh/synth.h"
#include "render/frame/registry.h"
#include "render_test_util.h"
#include "stability/differential_check.h"
#include "stability/fuzz_scene.h"

namespace tetcast {
namespace {

namespace fs = std::filesystem;

// The kept inputs: `corpus` (seeds and fixed findings, which must pass) or `findings` (open
// findings, which must still fail until they are fixed and moved to the corpus).
std::vector<fs::path> KeptInputs(const std::string& folder = "corpus") {
  std::vector<fs::path> files;
  const fs::path dir = fs::path(TETCAST_TEST_SOURCE_DIR) / ".." / "fuzz" / folder / "fuzz_renderers";
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<uint8_t> Bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

const RendererCheck* CheckOf(const DifferentialResult& r, const std::string& algorithm) {
  for (const RendererCheck& c : r.checks)
    if (c.algorithm == algorithm) return &c;
  return nullptr;
}

// Every kept input passes the fuzz target's check; together they reach each kind of mesh and
// view, and Bunyk's published failure shows up (and stays within its bound) on some of them.
TEST(FuzzCorpus, EverySeedPassesTheDifferentialCheck) {
  const auto files = KeptInputs();
  ASSERT_GE(files.size(), 10u);
  std::set<std::string> mesh_kinds;
  int valid = 0, degenerate_views = 0, hex_meshes = 0, bunyk_known = 0;
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.filename().string());
    const std::vector<uint8_t> bytes = Bytes(f);
    const auto scene = DecodeFuzzScene(bytes.data(), bytes.size());
    if (!scene) continue;
    ++valid;
    mesh_kinds.insert(scene->description.substr(0, scene->description.find(' ')));
    degenerate_views += scene->degenerate_view;
    hex_meshes += scene->mesh.NumHexes() > 0;
    const DifferentialResult r = CheckRenderersAgainstReference(scene->mesh, SceneFromYaml(scene->scene_yaml, "fuzz"));
    EXPECT_FALSE(r.HasFinding()) << scene->description << "\n" << scene->scene_yaml << r.Report();
    if (const RendererCheck* b = CheckOf(r, "bunyk"); b && b->outcome == DifferentialOutcome::kKnownFailure) {
      ++bunyk_known;
      EXPECT_GT(b->rays_lost + b->bad_pixels, 0u);
    }
  }
  EXPECT_GE(valid, static_cast<int>(files.size()) - 2) << "seeds that make no scene test nothing";
  EXPECT_EQ(mesh_kinds, (std::set<std::string>{"Delaunay", "tet", "hex", "mixed"}));
  EXPECT_GT(degenerate_views, 0);
  EXPECT_GT(hex_meshes, 0);
  EXPECT_GT(bunyk_known, 0) << "no seed shows Bunyk's published failure: its bound is not exercised";
}

// The decoder is a function of the bytes alone: the same input makes the same scene.
TEST(FuzzCorpus, TheSameBytesMakeTheSameScene) {
  for (const fs::path& f : KeptInputs()) {
    const std::vector<uint8_t> bytes = Bytes(f);
    const auto a = DecodeFuzzScene(bytes.data(), bytes.size()), b = DecodeFuzzScene(bytes.data(), bytes.size());
    ASSERT_EQ(a.has_value(), b.has_value());
    if (!a) continue;
    EXPECT_EQ(a->scene_yaml, b->scene_yaml);
    EXPECT_EQ(a->mesh.points.size(), b->mesh.points.size());
    EXPECT_EQ(a->mesh.tets, b->mesh.tets);
    EXPECT_EQ(a->mesh.hexes, b->mesh.hexes);
  }
}

// The open findings (cpp/fuzz/findings/fuzz_renderers/, see the corpus README): each still fails
// the check, in the renderers named, and nowhere else. When one is fixed this test says so, and
// the input moves to the corpus as a regression test.
TEST(FuzzCorpus, TheOpenFindingsStillFailWhereRecorded) {
  const std::map<std::string, std::set<std::string>> open = {
      // A collapsed point, a squeezed layer and cells cut at random: the renderers that resume a
      // ray from its pixel's list of boundary entries get 3 pixels wrong that the others and the
      // reference agree on.
      {"entry_lists_collapsed_cut_grid", {"bunyk", "meray", "emeray"}},
  };
  const auto files = KeptInputs("findings");
  ASSERT_EQ(files.size(), open.size());
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.filename().string());
    ASSERT_TRUE(open.count(f.filename().string()));
    const std::vector<uint8_t> bytes = Bytes(f);
    const auto scene = DecodeFuzzScene(bytes.data(), bytes.size());
    ASSERT_TRUE(scene.has_value());
    const DifferentialResult r = CheckRenderersAgainstReference(scene->mesh, SceneFromYaml(scene->scene_yaml, "fuzz"));
    std::set<std::string> failing;
    for (const RendererCheck& c : r.checks)
      if (c.outcome == DifferentialOutcome::kFinding) failing.insert(c.algorithm);
    EXPECT_EQ(failing, open.at(f.filename().string())) << r.Report();
  }
}

// Renderers wrong in the ways the check looks for: one that leaves the image empty, one that
// reports more steps than the rays can take, one that throws. Each is a finding.
class BrokenRenderer final : public Renderer {
 public:
  enum class Fault { kEmptyImage, kTooManySteps, kThrows };
  explicit BrokenRenderer(Fault f) : fault_(f) {}
  std::string Name() const override { return "broken"; }
  void Prepare(const Mesh& mesh) override { mesh_ = &mesh; }
  void Render(const FrameInput& frame, Image& image, FrameStats& stats) override {
    if (fault_ == Fault::kThrows) throw std::runtime_error("walked off the face table");
    auto ref = MakeRenderer("reference", RendererOptions{});
    ref->Prepare(*mesh_);
    ref->Render(frame, image, stats);
    if (fault_ == Fault::kEmptyImage)
      for (std::size_t i = 0; i < image.size(); ++i) image[i] = Pixel{};
    if (fault_ == Fault::kTooManySteps) stats.face_crossings = stats.face_crossings * 4 + 1000;
  }

 private:
  Fault fault_;
  const Mesh* mesh_ = nullptr;
};

TEST(FuzzCorpus, TheCheckFindsAWrongImageTooManyStepsAndAnException) {
  const Mesh mesh = MakeSynthMesh("delaunay?resolution=40");
  const Scene scene = SceneFromYaml("camera: {azimuth: 25, elevation: 35}\nimage: {width: 24, height: 24}\n");
  {
    const DifferentialResult r = CheckRenderersAgainstReference(mesh, scene);
    ASSERT_FALSE(r.HasFinding()) << r.Report();
    ASSERT_GT(r.reference_covered, 100u);
  }
  for (const auto fault : {BrokenRenderer::Fault::kEmptyImage, BrokenRenderer::Fault::kTooManySteps,
                           BrokenRenderer::Fault::kThrows}) {
    const ScopedRendererRegistration broken(
        {"broken", "a renderer with a fault", false,
         [fault](const RendererOptions&) -> std::unique_ptr<Renderer> { return std::make_unique<BrokenRenderer>(fault); },
         [](const RendererOptions&, const ScreenFootprint&, const MemoryLedger&) { return FrameBytes{}; }, true});
    const DifferentialResult r = CheckRenderersAgainstReference(mesh, scene);
    const RendererCheck* c = CheckOf(r, "broken");
    ASSERT_NE(c, nullptr);
    EXPECT_EQ(c->outcome, DifferentialOutcome::kFinding) << r.Report();
    EXPECT_TRUE(r.HasFinding());
  }
}

}  // namespace
}  // namespace tetcast
