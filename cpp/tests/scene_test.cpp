// Scenes: every shipped scene file loads, unknown keys are errors, overrides and `extends` work.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "mesh/synth.h"
#include "render/frame/renderer.h"
#include "scene/scene.h"
#include "test_data.h"

namespace tetcast {
namespace {

std::string RepoSceneDir() { return std::string(TETCAST_TEST_SOURCE_DIR) + "/../../configs/scenes"; }

TEST(Scene, EveryShippedSceneLoads) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(RepoSceneDir())) {
    if (e.path().extension() != ".yaml") continue;
    SCOPED_TRACE(e.path().string());
    const Scene s = LoadScene(e.path().string(), RepoSceneDir());
    EXPECT_EQ(s.name, e.path().stem().string());
    ++n;
  }
  EXPECT_GE(n, 5);
}

TEST(Scene, UnknownKeyIsAnErrorNamingFileAndKey) {
  try {
    SceneFromYaml("camera: {azimuth: 10, elevaton: 5}\n", "typo.yaml");
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("typo.yaml"), std::string::npos) << m;
    EXPECT_NE(m.find("elevaton"), std::string::npos) << m;
  }
  EXPECT_THROW(SceneFromYaml("integrator: simpson\n", "x.yaml"), InputError);
  EXPECT_THROW(SceneFromYaml("termination_opacity: 1.5\n", "x.yaml"), InputError);
  EXPECT_THROW(SceneFromYaml("extinction_scale: .inf\n", "x.yaml"), InputError);
  EXPECT_THROW(SceneFromYaml("extinction_scale: -1\n", "x.yaml"), InputError);
  EXPECT_THROW(SceneFromYaml("extinction_scale: .nan\n", "x.yaml"), InputError);
  EXPECT_NO_THROW(SceneFromYaml("extinction_scale: 1e300\n", "x.yaml"));
  EXPECT_THROW(SceneFromYaml("precision: half\n", "x.yaml"), InputError);
  EXPECT_THROW(SceneFromYaml("camera: {projection: perspective}\n", "x.yaml"), InputError);
  EXPECT_THROW(SceneFromYaml("transfer_function: {points: [[0.5, 2, 0, 0, 1]]}\n", "x.yaml"), InputError);
}

// What the scene fuzz target (cpp/fuzz/fuzz_scene_yaml.cpp) found the reader letting through: a
// key that is a YAML list escaped as yaml-cpp's own exception, and .nan / .inf were accepted as a
// background, a camera angle, a zoom or a scalar range. Each is now an InputError naming the key.
TEST(Scene, NonScalarKeysAndNonFiniteNumbersAreErrorsNamingTheKey) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"? [a]\n: 1\n", "not a plain name"},
      {"camera: {? [x] : 1}\n", "camera: has a key that is not a plain name"},
      {"background: [.nan, 0, 0]\n", "background: must be a finite number"},
      {"camera: {azimuth: .nan}\n", "camera.azimuth: must be a finite number"},
      {"camera: {elevation: -.inf}\n", "camera.elevation: must be a finite number"},
      {"camera: {zoom: .inf}\n", "camera.zoom: must be a finite number"},
      {"camera: {center: [0, .inf, 0]}\n", "camera.center: must be a finite number"},
      {"camera: {direction: [0, 0, .nan], up: [0, 1, 0]}\n", "camera.direction: must be a finite number"},
      {"scalar_range: [-.inf, .inf]\n", "scalar_range: must be a finite number"},
  };
  for (const auto& [yaml, message] : bad) {
    SCOPED_TRACE(yaml);
    try {
      SceneFromYaml(yaml, "fuzz.yaml");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("fuzz.yaml"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
  // The same through --set.
  EXPECT_THROW(SceneFromYaml("", "fuzz.yaml", "", {"camera.azimuth=.nan"}), InputError);
  // A zero up vector: the view would be NaNs (the fuzz target's finding); MakeView refuses it.
  const Scene zero_up = SceneFromYaml("camera: {direction: [1, 0, 21], up: [0, 0, 0]}\n", "fuzz.yaml");
  Bounds b;
  b.Extend({0, 0, 0});
  b.Extend({1, 1, 1});
  EXPECT_THROW(MakeView(zero_up.camera, b, 8, 8, "fuzz.yaml"), InputError);
}

TEST(Scene, PeerPresetMatchesTheAuthorsSetup) {
  const Scene s = LoadScene("peer-vfray", RepoSceneDir());
  EXPECT_EQ(s.camera.framing, Framing::kPeer);
  EXPECT_EQ(s.length_unit, LengthUnit::kLongestEdge);
  EXPECT_EQ(s.integrator.name, "psi");
  EXPECT_TRUE(s.integrator.psi_nearest);
  EXPECT_EQ(s.integrator.psi_table_size, 512);
  EXPECT_EQ(s.termination_opacity, 1.0);
  EXPECT_EQ(s.quantize, Quantize::kTruncate);
  // Four flat bands: red below 64/255, yellow from there, ... blue from 192/255.
  EXPECT_EQ(s.tf.Eval(0.1).g, 0.0);
  EXPECT_EQ(s.tf.Eval(64.0 / 255).g, 1.0);
  EXPECT_EQ(s.tf.Eval(0.99).b, 1.0);
  EXPECT_DOUBLE_EQ(s.tf.Eval(0.5).tau, 0.2);
  // Pixel centres on -h and +h of the largest half-extent, rays along +z.
  const Mesh cube = MakeSynthMesh("cube");
  const View v = MakeView(s.camera, cube.ComputeBounds(), 5, 5);
  const Vec3 first = v.ToWorld({0, 0, 0}), last = v.ToWorld({4, 4, 0});
  EXPECT_NEAR(first.x, 0.0, 1e-12);
  EXPECT_NEAR(first.y, 0.0, 1e-12);  // row 0 at y = -h (view-up is -y)
  EXPECT_NEAR(last.x, 1.0, 1e-12);
  EXPECT_NEAR(last.y, 1.0, 1e-12);
  EXPECT_NEAR(v.forward.z, 1.0, 1e-12);
}

TEST(Scene, ExtendsAndOverrides) {
  const Scene s = LoadScene("spx2", RepoSceneDir(), {"precision=double", "integrator.name=linear", "image.width=77"});
  EXPECT_EQ(s.precision, Precision::kDouble);
  EXPECT_EQ(s.integrator.name, "linear");
  EXPECT_EQ(s.width, 77);
  EXPECT_DOUBLE_EQ(s.extinction_scale, 6.0);  // from spx.yaml through extends
  EXPECT_THROW(LoadScene("spx2", RepoSceneDir(), {"no_such_key=1"}), InputError);
  EXPECT_THROW(LoadScene("spx2", RepoSceneDir(), {"precision"}), InputError);
}

TEST(Scene, OverridesOfYamlTextComeAfterIt) {
  // The Python package's scene dicts: YAML text, then the --size/--threads/--set overrides.
  const Scene s = SceneFromYaml("{extends: spx, image: {width: 20, height: 30}, threads: 1}", "scene dict",
                                RepoSceneDir(), {"image.width=64", "threads=2"});
  EXPECT_EQ(s.width, 64);
  EXPECT_EQ(s.height, 30);
  EXPECT_EQ(s.threads, 2);
  EXPECT_DOUBLE_EQ(s.extinction_scale, 6.0);  // from spx.yaml through extends
  try {
    SceneFromYaml("{}", "scene dict", RepoSceneDir(), {"colour=red"});
    FAIL() << "an unknown override key was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scene dict (--set)"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("colour"), std::string::npos) << e.what();
  }
}

TEST(Scene, DefaultSceneForAMeshIsItsOwnElseDefault) {
  EXPECT_EQ(DefaultSceneFor("blunt", RepoSceneDir()), RepoSceneDir() + "/blunt.yaml");
  EXPECT_EQ(DefaultSceneFor("my-own-mesh", RepoSceneDir()), RepoSceneDir() + "/default.yaml");
}

TEST(Scene, WorkSplitKey) {
  const Scene d = SceneFromYaml("threads: 2\n", "x.yaml");
  EXPECT_EQ(d.work_split, WorkSplit::kVisibleFaces);
  EXPECT_EQ(d.tile_size, 32);
  const Scene t = LoadScene("spx2", RepoSceneDir(), {"work_split.mode=image-tiles", "work_split.tile_size=16"});
  EXPECT_EQ(t.work_split, WorkSplit::kImageTiles);
  EXPECT_EQ(t.tile_size, 16);
  EXPECT_EQ(RendererOptions::FromScene(t).work_split, WorkSplit::kImageTiles);
  EXPECT_EQ(RendererOptions::FromScene(t).tile_size, 16);
  EXPECT_EQ(ToString(t.work_split), "image-tiles");
  EXPECT_THROW(SceneFromYaml("work_split: {mode: rows}\n", "x.yaml"), InputError);
  EXPECT_THROW(SceneFromYaml("work_split: {tile_size: 0}\n", "x.yaml"), InputError);
  EXPECT_THROW(SceneFromYaml("work_split: {tiles: 8}\n", "x.yaml"), InputError);
}

// work_split.balance is how tetcast-mpi's processes get their items; mesh-parts is tetcast-mpi's
// object-space division (a scene may name it; one process refuses to render it).
TEST(Scene, WorkSplitBalanceKey) {
  EXPECT_EQ(SceneFromYaml("threads: 1\n", "x.yaml").work_balance, WorkBalance::kDynamic);
  const Scene s = SceneFromYaml("work_split: {mode: image-tiles, balance: static}\n", "x.yaml");
  EXPECT_EQ(s.work_balance, WorkBalance::kStatic);
  EXPECT_EQ(ToString(s.work_balance), "static");
  EXPECT_THROW(SceneFromYaml("work_split: {balance: greedy}\n", "x.yaml"), InputError);
  const Scene parts = SceneFromYaml("work_split: {mode: mesh-parts}\n", "x.yaml");
  EXPECT_EQ(parts.work_split, WorkSplit::kMeshParts);
  EXPECT_EQ(ToString(parts.work_split), "mesh-parts");
}

TEST(Scene, ZSweepBandsKey) {
  EXPECT_EQ(SceneFromYaml("threads: 2\n", "x.yaml").zsweep_bands, 0);
  const Scene s = LoadScene("spx2", RepoSceneDir(), {"zsweep_bands=16"});
  EXPECT_EQ(s.zsweep_bands, 16);
  EXPECT_EQ(RendererOptions::FromScene(s).zsweep_bands, 16);
  EXPECT_THROW(SceneFromYaml("zsweep_bands: -1\n", "x.yaml"), InputError);
  EXPECT_THROW(SceneFromYaml("zsweep_bands: 70000\n", "x.yaml"), InputError);
  EXPECT_THROW(SceneFromYaml("zsweep_bands: many\n", "x.yaml"), InputError);
}

TEST(Scene, TransferFunctionFromItsOwnFile) {
  testing::TempDir dir;
  std::ofstream(dir.File("tf.yaml")) << "points: [[0, 0, 0, 0, 0], [1, 1, 1, 1, 3]]\n";
  std::ofstream(dir.File("s.yaml")) << "transfer_function: {file: tf.yaml}\n";
  const Scene s = LoadScene(dir.File("s.yaml"), dir.File(""));
  EXPECT_DOUBLE_EQ(s.tf.Eval(0.5).tau, 1.5);
  EXPECT_EQ(s.tf_name, "tf");
}

TEST(Camera, OrientationIsPreserved) {
  // The screen map must keep positively oriented tets positive (renderers rely on it).
  const Mesh m = MakeSynthMesh("delaunay");
  for (double az : {0.0, 37.0, 123.0, 271.0})
    for (double el : {-80.0, -10.0, 0.0, 45.0, 90.0}) {
      CameraSpec c;
      c.azimuth = az, c.elevation = el;
      const View v = MakeView(c, m.ComputeBounds(), 64, 48);
      const Tet& t = m.tets[0];
      const Vec3 a = v.ToScreen(m.points[t[0]]), b = v.ToScreen(m.points[t[1]]), cc = v.ToScreen(m.points[t[2]]),
                 d = v.ToScreen(m.points[t[3]]);
      EXPECT_GT(SignedVolume6(a, b, cc, d), 0) << az << " " << el;
    }
}

}  // namespace
}  // namespace tetcast
