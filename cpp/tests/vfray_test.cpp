// VF-Ray beyond the registry-wide suites (renderers_test.cpp): computedFaces' life cycle (empty
// after every visible face, each face computed at most once per visible face), memory against
// image size, the two ways of using threads against one thread, the degenerate strategies, and
// the structures the ledger reports.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "io/plot3d.h"
#include "mesh/structured_grid.h"
#include "mesh/synth.h"
#include "mesh/topology.h"
#include "render/vf/vfray.h"
#include "render_test_util.h"
#include "test_data.h"

namespace tetcast {
namespace {

using testing::ExpectAgreement;
using testing::RenderMesh;
using testing::RenderResult;

uint64_t Get(const std::map<std::string, uint64_t>& m, const std::string& k) {
  const auto it = m.find(k);
  return it == m.end() ? 0 : it->second;
}

Scene MakeScene(int size, const std::string& camera, const std::string& extra = "") {
  return SceneFromYaml("camera: " + camera + "\nimage: {width: " + std::to_string(size) + ", height: " +
                           std::to_string(size) + "}\nextinction_scale: 3\n" + extra,
                       "vfray-test-scene");
}

// The view of renderers_test.cpp's re-entry test: most central rays enter the mesh twice.
Scene ReentryScene(int size, const std::string& extra = "") {
  return MakeScene(size, "{azimuth: 90, elevation: 10}", "termination_opacity: 1\n" + extra);
}

RenderResult RenderVfRay(const Mesh& mesh, const Scene& scene, const VfRayOptions& vf) {
  return testing::RenderWith(*MakeVfRayRenderer(RendererOptions::FromScene(scene), vf), mesh, scene);
}

// A face by its vertices, whichever cell names it.
std::array<uint32_t, 3> FaceOf(const Mesh& mesh, uint32_t key) {
  auto v = LocalFaceVertices(mesh.tets[key / 4], static_cast<int>(key % 4));
  std::sort(v.begin(), v.end());
  return v;
}

bool SameImage(const Image& a, const Image& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].r != b[i].r || a[i].g != b[i].g || a[i].b != b[i].b || a[i].a != b[i].a) return false;
  return true;
}

std::size_t BytesWithoutPerPixelState(const MemoryLedger& ledger) {
  return ledger.TotalPeak() - ledger.Peak("run_compositor") - ledger.Peak("ray_flags");
}

// The thesis's "Limpar computedFaces" after every visible set: the list is empty and no cell slot
// points into it, so nothing of one visible face's work leaks into the next.
TEST(VfRay, ComputedFacesIsEmptyAfterEveryVisibleFace) {
  for (const std::string name : {"cavity", "torus", "delaunay"}) {
    SCOPED_TRACE(name);
    const Mesh mesh = MakeSynthMesh(name);
    std::size_t passes = 0, non_empty = 0;
    VfRayOptions vf;
    vf.on_pass = [&](const VfRayPass& p) {
      ++passes;
      non_empty += !p.computed.empty();
      EXPECT_EQ(p.list_size_after_clear, 0u);
      EXPECT_EQ(p.slots_in_use_after_clear, 0u);
    };
    const RenderResult r = RenderVfRay(mesh, ReentryScene(96), vf);
    EXPECT_EQ(passes, Get(r.stats.counters, "visible_faces"));
    EXPECT_GT(non_empty, passes / 4) << "the passes must have done some work";
  }
}

// Insert-or-load through the cell slots: within one visible face no face is computed twice, and
// every face a ray left a cell by was in computedFaces (so faces_computed >= distinct faces
// crossed). Across visible faces a face may be computed again: that is the published trade.
TEST(VfRay, EachFaceIsComputedAtMostOncePerVisibleFace) {
  for (const std::string name : {"cavity", "cshape", "delaunay"}) {
    SCOPED_TRACE(name);
    const Mesh mesh = MakeSynthMesh(name);
    std::size_t computed_sum = 0, duplicates = 0, crossed_not_computed = 0, recomputed_later = 0;
    std::set<std::array<uint32_t, 3>> crossed_anywhere, computed_before;
    VfRayOptions vf;
    vf.on_pass = [&](const VfRayPass& p) {
      std::set<std::array<uint32_t, 3>> here;
      for (uint32_t k : p.computed) {
        const auto f = FaceOf(mesh, k);
        duplicates += !here.insert(f).second;
        recomputed_later += computed_before.count(f);
      }
      computed_sum += p.computed.size();
      for (uint32_t k : p.crossed) {
        const auto f = FaceOf(mesh, k);
        crossed_anywhere.insert(f);
        crossed_not_computed += !here.count(f);
      }
      computed_before.insert(here.begin(), here.end());
    };
    const RenderResult r = RenderVfRay(mesh, MakeScene(128, "{azimuth: 25, elevation: 35}"), vf);
    EXPECT_EQ(duplicates, 0u);
    EXPECT_EQ(crossed_not_computed, 0u);
    const uint64_t computed = Get(r.stats.counters, "faces_computed");
    EXPECT_EQ(computed, computed_sum);
    EXPECT_GE(computed, crossed_anywhere.size());
    EXPECT_GT(Get(r.stats.counters, "faces_reused"), computed) << "neighbouring rays must share faces";
    EXPECT_GT(recomputed_later, 0u) << "faces crossed from two visible faces are computed twice";
    // Every step loads or computes at least its exit face.
    EXPECT_GE(computed + Get(r.stats.counters, "faces_reused"), r.stats.face_crossings);
  }
}

// VF-Ray's point: apart from per-pixel compositing state, memory barely depends on the image.
// Between 64 and 256 pixels (16 times the pixels) everything else grows by under 2%, while the
// run compositor grows with the pixels.
TEST(VfRay, MemoryIsNearlyIndependentOfImageSize) {
  SynthOptions o;
  o.resolution = 16;  // 20,480 tets
  const Mesh mesh = MakeSynthMesh("box", o);
  const std::string camera = "{azimuth: 25, elevation: 35}";
  const RenderResult small = RenderVfRay(mesh, MakeScene(64, camera), {});
  const RenderResult large = RenderVfRay(mesh, MakeScene(256, camera), {});
  const double a = double(BytesWithoutPerPixelState(small.ledger));
  const double b = double(BytesWithoutPerPixelState(large.ledger));
  RecordProperty("bytes_64", std::to_string(small.ledger.TotalPeak()));
  RecordProperty("bytes_256", std::to_string(large.ledger.TotalPeak()));
  EXPECT_LT(b, a * 1.02) << a << " -> " << b;
  EXPECT_GE(large.ledger.Peak("run_compositor"), 256u * 256 * 4);
  // The list itself grows with the pixels per visible face, but stays tiny next to the mesh.
  EXPECT_GE(large.ledger.Peak("computed_faces"), small.ledger.Peak("computed_faces"));
  EXPECT_LT(large.ledger.Peak("computed_faces"), large.ledger.Peak("cells") / 10);
}

// Threads, both ways, give the image of one thread bit for bit: each visible face (or each visible
// face within a tile) starts from an empty computedFaces, face planes are computed in a canonical
// vertex order, and the run compositor composites each pixel's runs in depth order whatever order
// they arrive in.
TEST(VfRay, ThreadsGiveTheImageOfOneThread) {
  struct Case {
    std::string mesh;
    Scene scene;
  };
  const std::vector<Case> cases = {
      {"torus", ReentryScene(96)},
      {"cavity", ReentryScene(96)},
      {"cshape", ReentryScene(96, "precision: double\n")},
      {"delaunay", MakeScene(128, "{azimuth: 25, elevation: 35}", "integrator: psi\n")},
  };
  for (const Case& c : cases) {
    const Mesh mesh = MakeSynthMesh(c.mesh);
    const RenderResult one = RenderVfRay(mesh, c.scene, {});
    for (const WorkSplit split : {WorkSplit::kVisibleFaces, WorkSplit::kImageTiles}) {
      for (const int threads : {1, 2, 3}) {
        const bool tiles = split == WorkSplit::kImageTiles;
        if (!tiles && threads == 1) continue;
        SCOPED_TRACE(c.mesh + (tiles ? " tiles" : " groups") + " x" + std::to_string(threads));
        Scene scene = c.scene;
        scene.threads = threads;
        scene.work_split = split;
        scene.tile_size = 16;  // several tiles even at 96 pixels, so visible faces are cut by tiles
        const RenderResult got = RenderVfRay(mesh, scene, {});
        EXPECT_TRUE(SameImage(got.image, one.image));
        EXPECT_EQ(got.stats.rays, one.stats.rays);
        EXPECT_EQ(got.stats.reentries, one.stats.reentries);
        EXPECT_EQ(got.stats.face_crossings, one.stats.face_crossings);
        EXPECT_EQ(Get(got.stats.counters, "spilled_pixels"), Get(one.stats.counters, "spilled_pixels"));
        if (tiles) {
          EXPECT_GT(Get(got.stats.counters, "visible_face_passes"), Get(got.stats.counters, "visible_faces"));
        }
      }
    }
  }
}

TEST(VfRay, ThreadsGiveTheImageOfOneThreadOnBlunt) {
  TETCAST_REQUIRE_DATA(x, "bluntfin/bluntfinxyz.bin");
  TETCAST_REQUIRE_DATA(q, "bluntfin/bluntfinq.bin");
  const Mesh blunt = TetrahedralizeGrid(MakePlot3dGrid(x, q, "density"));
  const Scene scene = MakeScene(160, "{azimuth: 30, elevation: 20}", "extinction_scale: 8\n");
  const RenderResult one = RenderVfRay(blunt, scene, {});
  for (const WorkSplit split : {WorkSplit::kVisibleFaces, WorkSplit::kImageTiles}) {
    Scene two = scene;
    two.threads = 2;
    two.work_split = split;
    const RenderResult got = RenderVfRay(blunt, two, {});
    EXPECT_TRUE(SameImage(got.image, one.image)) << ToString(split);
    EXPECT_EQ(got.stats.face_crossings, one.stats.face_crossings);
  }
}

// Blunt's plate and fin have cells whose faces are seen nearly edge-on: their planes are
// ill-conditioned, and at 1024 pixels one ray's exit depth from the plane fell before its entry,
// which hid the exit from the inclusion test; the exit interpolated from the vertices finds it.
TEST(VfRay, NoRayIsLostOnBluntAt1024) {
  TETCAST_REQUIRE_DATA(x, "bluntfin/bluntfinxyz.bin");
  TETCAST_REQUIRE_DATA(q, "bluntfin/bluntfinq.bin");
  const Mesh blunt = TetrahedralizeGrid(MakePlot3dGrid(x, q, "density"));
  const Scene scene = LoadScene("blunt", std::string(TETCAST_TEST_SOURCE_DIR) + "/../../configs/scenes",
                                {"image.width=1024", "image.height=1024"});
  const RenderResult r = RenderVfRay(blunt, scene, {});
  EXPECT_EQ(r.stats.rays_lost, 0u);
  EXPECT_EQ(Get(r.stats.degenerate, "useset_failed"), 0u);
  EXPECT_GT(Get(r.stats.degenerate, "interpolated_exit"), 0u);
  EXPECT_GT(Get(r.stats.degenerate, "useset_resolved"), 0u);
}

// The rays that enter twice deliver two runs; the compositor sees every pixel with more than one
// and must order them. With depth-sorted visible faces some still arrive back to front.
TEST(VfRay, ReenteringRaysGoThroughTheRunCompositor) {
  const Mesh torus = MakeSynthMesh("torus");
  const Scene scene = ReentryScene(96);
  const RenderResult r = RenderVfRay(torus, scene, {});
  EXPECT_GT(r.stats.reentries, 100u);
  EXPECT_EQ(r.stats.boundary_entries, r.stats.rays + r.stats.reentries);
  EXPECT_GT(Get(r.stats.counters, "spilled_pixels"), 100u);
  EXPECT_GE(Get(r.stats.counters, "spilled_runs"), 2 * Get(r.stats.counters, "spilled_pixels"));
  ExpectAgreement(r, RenderMesh("reference", torus, scene), scene, "torus");
}

// The published strategy (Use-set search) and the two alternatives all finish on the aligned grid
// (rays through vertices and along edges), count their events, and lose no ray there.
TEST(VfRay, DegenerateStrategiesOnTheAlignedGrid) {
  const Mesh mesh = MakeSynthMesh("aligned");
  const std::string base =
      "camera: {direction: [0, 0, -1], up: [0, 1, 0], framing: peer}\nimage: {width: 121, height: 121}\n"
      "max_steps_per_ray: 5000\n";
  const Scene ref_scene = SceneFromYaml(base, "aligned-scene");
  const RenderResult ref = RenderMesh("reference", mesh, ref_scene);
  for (const std::string strategy : {"useset", "none", "perturb"}) {
    SCOPED_TRACE(strategy);
    const Scene scene = SceneFromYaml(base + "degenerate: " + strategy + "\n", "aligned-scene");
    const RenderResult r = RenderVfRay(mesh, scene, {});
    EXPECT_GT(Get(r.stats.degenerate, "multiple_exits"), 1000u);
    EXPECT_EQ(Get(r.stats.degenerate, "step_bound"), 0u);
    EXPECT_EQ(r.stats.rays_lost, 0u);
    EXPECT_EQ(r.ledger.Peak("use_sets") > 0, strategy == "useset") << "Use-sets only when the strategy uses them";
    if (strategy == "useset") {
      EXPECT_GT(Get(r.stats.degenerate, "useset_resolved"), 1000u);
      EXPECT_EQ(Get(r.stats.degenerate, "useset_failed"), 0u);
    }
    if (strategy == "perturb") {
      EXPECT_GT(Get(r.stats.degenerate, "perturbed"), 1000u);
    }
    ExpectAgreement(r, ref, scene, "aligned / " + strategy);
  }
}

// The default strategy is the published one, the Use-set search.
TEST(VfRay, DefaultStrategyIsTheUseSetSearch) {
  const Mesh mesh = MakeSynthMesh("aligned");
  const Scene scene = SceneFromYaml(
      "camera: {direction: [0, 0, -1], up: [0, 1, 0], framing: peer}\nimage: {width: 121, height: 121}\n",
      "aligned-scene");
  const RenderResult r = RenderMesh("vfray", mesh, scene);
  EXPECT_GT(Get(r.stats.degenerate, "useset_resolved"), 0u);
  EXPECT_GT(r.ledger.Peak("use_sets"), 0u);
}

// The alternatives also agree with the reference where rays are not degenerate by construction.
TEST(VfRay, AlternativeStrategiesAgreeOnSyntheticMeshes) {
  for (const std::string name : {"cavity", "cshape", "torus", "delaunay"}) {
    const Mesh mesh = MakeSynthMesh(name);
    for (const std::string strategy : {"none", "perturb"}) {
      const Scene scene = MakeScene(128, "{azimuth: 25, elevation: 35}", "degenerate: " + strategy + "\n");
      const RenderResult ref = RenderMesh("reference", mesh, scene);
      const RenderResult got = RenderVfRay(mesh, scene, {});
      ExpectAgreement(got, ref, scene, name + " / " + strategy);
      EXPECT_EQ(got.stats.rays_lost, 0u) << name << " / " << strategy;
    }
  }
}

// The ledger names each structure of the published design, with exact sizes where they are fixed
// by the mesh.
TEST(VfRay, ReportsMemoryByStructure) {
  const Mesh mesh = MakeSynthMesh("cavity");
  Scene scene = ReentryScene(64);
  scene.threads = 2;
  const RenderResult r = RenderVfRay(mesh, scene, {});
  for (const std::string k : {"vertices", "cells", "use_sets", "neighbours", "boundary_faces", "visible_faces",
                              "computed_faces", "cell_face_slots", "run_compositor", "ray_flags"})
    EXPECT_GT(r.ledger.Peak(k), 0u) << k;
  const std::size_t T = mesh.NumTets();
  EXPECT_EQ(r.ledger.Peak("cells"), T * 16);
  EXPECT_EQ(r.ledger.Peak("neighbours"), T * 16);
  EXPECT_EQ(r.ledger.Peak("cell_face_slots"), 2 * T * 16) << "one slot array per worker";
  EXPECT_EQ(r.ledger.Peak("vertices"), mesh.NumVertices() * 16);
  EXPECT_GE(r.ledger.Peak("run_compositor"), 64u * 64 * 8);
  EXPECT_GT(Get(r.stats.counters, "computed_faces_peak"), 0u);
  EXPECT_GT(Get(r.stats.counters, "visible_faces"), 0u);
}

}  // namespace
}  // namespace tetcast
