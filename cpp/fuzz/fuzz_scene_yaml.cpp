// libFuzzer target: the scene reader on what a user writes, a scene file and `--set` overrides.
// The input is the YAML text up to the first NUL byte, then NUL-separated KEY=VALUE overrides.
// InputError is the accepted outcome of bad input; any other exception escaping is a finding.
// A scene the reader accepts must hold what the renderers rely on: finite numbers where they
// compute, a view MakeView either makes (finite) or refuses with InputError, an integrator, and a
// frame of one tet that renders to finite pixels.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/error.h"
#include "integrate/integrator.h"
#include "mesh/synth.h"
#include "render/frame/registry.h"
#include "scene/scene.h"

namespace {

void Require(bool ok, const char* what, const std::string& text) {
  if (!ok) {
    std::fprintf(stderr, "fuzz: the scene reader accepted %s\n--- input:\n%s\n---\n", what, text.c_str());
    std::abort();
  }
}

bool Finite(const tetcast::Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// What a scene the reader accepted must hold, and one small frame of it.
void ExerciseScene(tetcast::Scene s, const std::string& text) {
  Require(s.width >= 1 && s.height >= 1, "an image without pixels", text);
  Require(std::isfinite(s.background[0]) && std::isfinite(s.background[1]) && std::isfinite(s.background[2]),
          "a background that is not finite", text);
  const tetcast::CameraSpec& c = s.camera;
  Require(std::isfinite(c.azimuth) && std::isfinite(c.elevation) && std::isfinite(c.zoom) && std::isfinite(c.margin) &&
              Finite(c.direction) && Finite(c.up) && (!c.has_center || Finite(c.center)),
          "a camera that is not finite", text);
  Require(std::isfinite(s.extinction_scale) && s.extinction_scale >= 0, "an extinction scale that is not finite", text);
  static const tetcast::Mesh one_tet = tetcast::MakeSynthMesh("onetet");
  // Keep the frame small and cheap: a few pixels, one thread, a small Psi table.
  s.width = std::min(s.width, 6);
  s.height = std::min(s.height, 6);
  s.threads = 1;
  s.integrator.psi_table_size = std::min(s.integrator.psi_table_size, 32);
  try {
    const auto integrator = tetcast::MakeIntegrator(s.integrator, s.tf, s.source);
    const tetcast::FrameInput frame = tetcast::MakeFrameInput(s, one_tet, *integrator);
    Require(Finite(frame.view.origin) && Finite(frame.view.right) && Finite(frame.view.down) &&
                Finite(frame.view.forward) && std::isfinite(frame.view.pixel_size) && frame.view.pixel_size > 0,
            "a camera whose view is not finite", text);
    auto renderer = tetcast::MakeRenderer("reference", tetcast::RendererOptions::FromScene(s));
    renderer->Prepare(one_tet);
    tetcast::Image image(frame.view.width, frame.view.height);
    tetcast::FrameStats stats;
    renderer->Render(frame, image, stats);
    for (std::size_t i = 0; i < image.size(); ++i) {
      const tetcast::Pixel& p = image[i];
      Require(std::isfinite(p.r) && std::isfinite(p.g) && std::isfinite(p.b) && p.a >= 0 && p.a <= 1,
              "a scene that renders pixels that are not finite or an opacity outside [0, 1]", text);
    }
  } catch (const tetcast::InputError&) {
    // MakeView refuses a zero or parallel direction and up with the scene named: accepted.
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t end = input.find('\0');
  const std::string yaml = input.substr(0, end);
  std::vector<std::string> overrides;
  for (std::size_t at = end; at != std::string::npos && at < input.size();) {
    const std::size_t next = input.find('\0', at + 1);
    overrides.push_back(input.substr(at + 1, next == std::string::npos ? std::string::npos : next - at - 1));
    at = next;
  }
  tetcast::Scene scene;
  try {
    scene = tetcast::SceneFromYaml(yaml, "fuzz.yaml", "", overrides);
  } catch (const tetcast::InputError&) {
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: the scene reader let through %s instead of an InputError\n--- input:\n%s\n---\n",
                 e.what(), input.c_str());
    std::abort();
  }
  ExerciseScene(scene, input);
  return 0;
}
