// The seam the distributed frame renders through (render/frame/frame_part.h), without MPI: a frame
// split between simulated processes, each rendering its items with a FramePart, gives the
// one-process image bit for bit when the runs of groups of visible faces are composited by their
// pixels' owner (in item order, as the distributed frame does), and when image tiles are taken
// from each process's own image.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mesh/synth.h"
#include "render/frame/frame_part.h"
#include "render_test_util.h"

namespace tetcast {
namespace {

struct KeptRun {
  std::size_t item, pixel;
  float z0;
  Pixel colour;
};

// Process `rank` of `processes`: items rank, rank + processes, ... (the static balance), its runs
// recorded with their item.
class TestPart final : public FramePart {
 public:
  TestPart(int rank, int processes) : rank_(rank), processes_(processes) {}
  void Begin(WorkItemKind kind, std::size_t items) override {
    ++begins, this->kind = kind, this->items = items;
    next_ = static_cast<std::size_t>(rank_);
  }
  std::optional<std::size_t> Next() override {
    if (next_ >= items) return std::nullopt;
    current_ = next_;
    rendered.push_back(next_);
    next_ += static_cast<std::size_t>(processes_);
    return current_;
  }
  void AddRun(std::size_t p, float z0, const Pixel& run) override { runs.push_back({current_, p, z0, run}); }

  int begins = 0;
  WorkItemKind kind = WorkItemKind::kVisibleFaceGroups;
  std::size_t items = 0;
  std::vector<std::size_t> rendered;
  std::vector<KeptRun> runs;

 private:
  int rank_, processes_;
  std::size_t next_ = 0, current_ = 0;
};

bool SameBits(const Image& a, const Image& b) {
  return a.size() == b.size() && std::memcmp(&a[0], &b[0], a.Bytes()) == 0;
}

class FramePartTest : public ::testing::TestWithParam<std::string> {};

// The cavity: rays through its middle leave the mesh and re-enter, so pixels get runs from
// several visible faces, in general made by different processes.
TEST_P(FramePartTest, ProcessesTogetherMakeTheOneProcessImage) {
  const std::string algorithm = GetParam();
  const Mesh mesh = MakeSynthMesh("cavity");
  for (const std::string mode : {"visible-faces", "image-tiles"}) {
    const Scene scene = SceneFromYaml("image: {width: 72, height: 72}\nwork_split: {mode: " + mode + ", tile_size: 16}\n");
    const Image whole = testing::RenderMesh(algorithm, mesh, scene).image;
    for (const int processes : {1, 2, 3}) {
      SCOPED_TRACE(mode + " on " + std::to_string(processes) + " processes");
      std::vector<KeptRun> all;
      Image joined(72, 72);
      std::size_t items = 0, rendered = 0;
      for (int rank = 0; rank < processes; ++rank) {
        TestPart part(rank, processes);
        RendererOptions options = RendererOptions::FromScene(scene);
        options.part = &part;
        const testing::RenderResult r = testing::RenderWith(*MakeRenderer(algorithm, options), mesh, scene);
        ASSERT_EQ(part.begins, 1);
        items = part.items;
        rendered += part.rendered.size();
        if (mode == "visible-faces") {
          EXPECT_EQ(part.kind, WorkItemKind::kVisibleFaceGroups);
          const uint64_t visible = r.stats.counters.at("visible_faces");
          EXPECT_EQ(items, (visible + FramePart::kFacesPerGroup - 1) / FramePart::kFacesPerGroup);
          EXPECT_TRUE(SameBits(r.image, Image(72, 72))) << "a process composited runs it should have handed over";
          all.insert(all.end(), part.runs.begin(), part.runs.end());
        } else {
          EXPECT_EQ(part.kind, WorkItemKind::kImageTiles);
          EXPECT_TRUE(part.runs.empty());
          const TileGrid grid{72, 72, 16};
          EXPECT_EQ(items, grid.NumTiles());
          for (const std::size_t t : part.rendered) {
            const TileRect rect = grid.Rect(t);
            for (int y = rect.y0; y < rect.y1; ++y)
              for (int x = rect.x0; x < rect.x1; ++x) joined.At(x, y) = r.image.At(x, y);
          }
        }
      }
      EXPECT_EQ(rendered, items) << "every item rendered once";
      if (mode == "visible-faces") {
        std::stable_sort(all.begin(), all.end(), [](const KeptRun& a, const KeptRun& b) { return a.item < b.item; });
        RunCompositor owner;
        owner.Reset(72, 72);
        for (const KeptRun& k : all) owner.AddKeptRun(joined, k.pixel, k.z0, k.colour);
        owner.Resolve(joined, scene.termination_opacity);
        if (processes == 1) {
          EXPECT_GT(owner.SpilledPixels(), 0u) << "no pixel with several runs: the test proves less";
        }
      }
      EXPECT_TRUE(SameBits(joined, whole));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(VfFamily, FramePartTest, ::testing::Values("vfray", "evfray", "evfray-fast"),
                         [](const auto& info) {
                           std::string n = info.param;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

}  // namespace
}  // namespace tetcast
