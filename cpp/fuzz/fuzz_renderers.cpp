// libFuzzer target: differential fuzzing of every renderer. The bytes become a small valid scene
// (stability/fuzz_scene.h: Delaunay meshes of coplanar points, jittered, collapsed, squeezed and
// holed grids, hexes and mixed cells; views along any direction, along axes, grazing, and with
// pixel centres on vertices and edges), rendered by every registered renderer and the reference
// and checked (stability/differential_check.h). A finding prints the scene and every renderer's
// result, and aborts so that libFuzzer keeps the input; replay one with
//   build-fuzz/bin/fuzz_renderers FILE
// and add it, minimized, to cpp/fuzz/corpus/fuzz_renderers/ (cpp/tests/fuzz_corpus_test.cpp
// replays that folder in every test build).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "scene/scene.h"
#include "stability/differential_check.h"
#include "stability/fuzz_scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto scene = tetcast::DecodeFuzzScene(data, size);
  if (!scene) return 0;
  const tetcast::Scene s = tetcast::SceneFromYaml(scene->scene_yaml, "fuzz-scene");
  const tetcast::DifferentialResult r = tetcast::CheckRenderersAgainstReference(scene->mesh, s);
  if (r.HasFinding()) {
    std::fprintf(stderr, "fuzz: renderer finding on %s (%zu cells)\nscene:\n%s%s", scene->description.c_str(),
                 scene->mesh.NumCells(), scene->scene_yaml.c_str(), r.Report().c_str());
    std::abort();
  }
  return 0;
}
