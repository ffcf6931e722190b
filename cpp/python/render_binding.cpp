// tetcast._core.render: one measured frame (run/measured_frame.h, as `tetcast render` runs it)
// with the GIL released, and the frame it returns: the float image as numpy, the metrics as JSON,
// and the PNG and .npy writers of the CLI.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <optional>

#include "bindings.h"
#include "bound_mesh.h"
#include "io/image_io.h"
#include "measure/metrics.h"
#include "render/frame/image_compare.h"
#include "render/frame/memory_estimate.h"
#include "render/frame/registry.h"
#include "run/measured_frame.h"

namespace nb = nanobind;

namespace tetcast::python {
namespace {

struct BoundFrame {
  MeasuredFrame frame;
  Scene scene;
  std::vector<float> rgba;  // ComposeOverBackground(frame.image): what .npy files hold
  std::string metrics_json;
};

BoundFrame Render(const BoundMesh& mesh, const std::string& algorithm, std::optional<std::string> scene_yaml,
                  std::optional<std::string> scene_file, const std::string& scene_dir, int size, int threads,
                  const std::vector<std::string>& settings, const std::string& memory_limit) {
  // The same overrides as `tetcast render --size --threads --set`.
  std::vector<std::string> overrides = settings;
  if (size < 0 || size > 65536) throw nb::value_error(("size must be in 1..65536, got " + std::to_string(size)).c_str());
  if (threads < 0 || threads > 1024)
    throw nb::value_error(("threads must be in 1..1024, got " + std::to_string(threads)).c_str());
  if (size > 0) {
    overrides.push_back("image.width=" + std::to_string(size));
    overrides.push_back("image.height=" + std::to_string(size));
  }
  if (threads > 0) overrides.push_back("threads=" + std::to_string(threads));
  BoundFrame out;
  if (scene_yaml) out.scene = SceneFromYaml(*scene_yaml, "scene dict", scene_dir, overrides);
  else if (scene_file) out.scene = LoadScene(*scene_file, scene_dir, overrides);
  else out.scene = LoadScene(DefaultSceneFor(MeshName(mesh.path.empty() ? mesh.mesh.source : mesh.path), scene_dir),
                             scene_dir, overrides);

  FrameRequest request;
  request.algorithm = algorithm;
  request.memory_limit = memory_limit.empty() ? 0 : ParseByteSize(memory_limit, "memory_limit");
  request.keeps_float_copy = true;  // the numpy image
  {
    nb::gil_scoped_release released;
    out.frame = RenderMeasuredFrame(request, out.scene, mesh.mesh);
    out.rgba = ComposeOverBackground(out.frame.image, out.scene.background);
  }
  out.metrics_json =
      out.frame.MetricsJson(algorithm, mesh.path.empty() ? mesh.mesh.source : mesh.path, mesh.sha256, mesh.mesh, out.scene)
          .dump();
  return out;
}

// The accuracy tables' error measures (render/frame/image_compare.h) of `test` against `reference`.
nb::dict ImageErrorOf(const BoundFrame& test, const BoundFrame& reference) {
  const Image& t = test.frame.image;
  const Image& r = reference.frame.image;
  if (t.width() != r.width() || t.height() != r.height())
    throw nb::value_error(("cannot compare a " + std::to_string(t.width()) + "x" + std::to_string(t.height()) +
                           " frame with a " + std::to_string(r.width()) + "x" + std::to_string(r.height()) + " one")
                              .c_str());
  if (test.scene.background != reference.scene.background)
    throw nb::value_error("cannot compare frames rendered over different backgrounds");
  const ImageError e = CompareImages(t, r, test.scene.background);
  nb::dict d;
  d["rmse"] = e.rmse;
  d["max_error"] = e.max_error;
  d["psnr"] = e.psnr;
  d["share_over_1"] = e.frac_over_1;
  d["share_over_2"] = e.frac_over_2;
  d["pixels"] = e.pixels;
  d["covered"] = e.covered_by_reference;
  d["lost"] = e.lost;
  return d;
}

nb::list Algorithms() {
  nb::list out;
  for (const auto& r : Renderers()) {
    nb::dict d;
    d["name"] = r.name;
    d["description"] = r.description;
    d["from_thesis"] = r.from_thesis;
    d["available"] = r.make != nullptr;
    d["renders_hexahedra"] = r.renders_hexahedra;
    out.append(d);
  }
  return out;
}

}  // namespace

void BindRender(nb::module_& m) {
  nb::class_<BoundFrame>(m, "Frame")
      .def_prop_ro("image", [](nb::handle self) {
        const BoundFrame& f = nb::cast<const BoundFrame&>(self);
        const std::size_t h = f.frame.image.height(), w = f.frame.image.width();
        return nb::ndarray<nb::numpy, const float>(f.rgba.data(), {h, w, 4}, self);
      })
      .def_prop_ro("metrics_json", [](const BoundFrame& f) { return f.metrics_json; })
      .def("save_png", [](const BoundFrame& f, const std::string& path) {
        WritePng(f.frame.image, f.scene.background, f.scene.quantize, path);
      }, nb::arg("path"))
      .def("save_npy", [](const BoundFrame& f, const std::string& path) {
        WriteNpy(f.frame.image, f.scene.background, path);
      }, nb::arg("path"));
  m.def("render", &Render, nb::arg("mesh"), nb::arg("algorithm"), nb::arg("scene_yaml").none(),
        nb::arg("scene_file").none(), nb::arg("scene_dir"), nb::arg("size"), nb::arg("threads"),
        nb::arg("settings"), nb::arg("memory_limit"));
  m.def("algorithms", &Algorithms);
  m.def("image_error", &ImageErrorOf, nb::arg("test"), nb::arg("reference"));
}

}  // namespace tetcast::python
