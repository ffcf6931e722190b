#include "stability/stability_cases.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>

#include "core/error.h"
#include "measure/process_memory.h"
#include "measure/stopwatch.h"
#include "mesh/synth.h"
#include "render/frame/memory_estimate.h"
#include "render/frame/registry.h"
#include "scene/scene.h"

namespace tetcast {
namespace {

const char* kOblique = "camera: {azimuth: 25, elevation: 35}\nimage: {width: 96, height: 96}\nextinction_scale: 3\n";

}  // namespace

const std::vector<StabilityCase>& StabilityCases() {
  static const std::vector<StabilityCase> cases = {
      {"scale-1e-6", "box scaled by 1e-6", "synth:box?scale=1e-6", kOblique, true},
      {"scale-1e6", "box scaled by 1e6", "synth:box?scale=1e6", kOblique, true},
      {"offset-1e6", "box moved 1e6 from the origin (float cancellation)", "synth:box?offset=1e6,1e6,1e6",
       kOblique, true},
      {"offset-1e6-scale-1e-3", "small box far from the origin", "synth:box?scale=1e-3&offset=1e6,-1e6,1e6",
       kOblique, true},
      {"slivers", "Delaunay of a jittered lattice: many slivers", "synth:sliver", kOblique, false},
      {"near-flat-layer", "a layer of 1e-9 thick tets", "synth:flat", kOblique, false},
      {"edge-on-faces", "box seen exactly along an axis: side faces edge-on, rays grazing them", "synth:box",
       "camera: {direction: [0, 0, -1], up: [0, 1, 0]}\nimage: {width: 96, height: 96}\nextinction_scale: 3\n",
       false},
      {"grazing", "box seen 1e-7 degrees off an axis", "synth:box",
       "camera: {azimuth: 1e-7, elevation: 1e-7}\nimage: {width: 96, height: 96}\nextinction_scale: 3\n", false},
      {"vertex-edge-rays", "axis-aligned grid seen along an axis with pixel centres on its vertices",
       "synth:aligned",
       "camera: {direction: [0, 0, -1], up: [0, 1, 0], framing: peer}\nimage: {width: 121, height: 121}\n"
       "extinction_scale: 3\n",
       false},
      // Opacities of about 1e-12, far below the 0.01 that counts a pixel as covered: the reference
      // covers nothing by design, and agreeing means staying as clear (the unit tests check that
      // the rays are there and the image is nearly, not exactly, clear).
      {"extinction-near-zero", "extinction 1e-12: almost transparent", "synth:box",
       std::string(kOblique) + "transfer_function: {points: [[0, 1, 1, 1, 1e-12], [1, 0, 0, 1, 1e-12]]}\n", true, 1,
       false, /*reference_empty=*/true},
      {"extinction-huge", "extinction 1e6: saturates within one cell", "synth:box",
       std::string(kOblique) + "transfer_function: {points: [[0, 1, 1, 1, 1e6], [1, 0, 0, 1, 1e6]]}\n", true},
      // tau * length overflows to infinity in every cell (1e6 per unit times a scale of 1e300):
      // partial pre-integration's gamma = d / (1 + d) is then inf / inf, and evfray-fast's one
      // division for both gammas overflows even sooner; each must still read the table's thick end.
      {"extinction-overflow", "optical depth beyond the double range, psi integrator", "synth:box",
       "camera: {azimuth: 25, elevation: 35}\nimage: {width: 96, height: 96}\nextinction_scale: 1e300\n"
       "integrator: psi\ntransfer_function: {points: [[0, 1, 1, 1, 1e6], [1, 0, 0, 1, 1e6]]}\n",
       true},
      // A constant field normalises to t = 0 everywhere (render/frame_input.cpp), where the default
      // rainbow is clear: the transfer function here has extinction at t = 0, so that the case
      // renders something to agree on (with the rainbow, every renderer agreed on an empty image).
      {"constant-field", "constant scalar", "synth:cube",
       std::string(kOblique) + "transfer_function: {points: [[0, 1, 0.5, 0.25, 2], [1, 0, 0, 1, 8]]}\n", true},
      {"outside-view", "mesh entirely outside the image", "synth:box",
       "camera: {azimuth: 25, elevation: 35, center: [50, 50, 50], zoom: 20}\nimage: {width: 64, height: 64}\n",
       true, 1, false, /*reference_empty=*/true},
      {"one-tet", "a single tetrahedron", "synth:onetet", kOblique, true},
      // The single pixel looks at the bounding-box centre; on the box grid that is a vertex (a
      // degenerate ray), so this case uses the irregular Delaunay mesh.
      {"one-pixel", "a 1x1 image", "synth:delaunay",
       "camera: {azimuth: 25, elevation: 35}\nimage: {width: 1, height: 1}\n", true},
      // 268 million pixels: the frame buffer alone is 4 GiB. Renderers whose estimate exceeds the
      // memory limit are refused before they allocate; the others run (tracked bytes, peak RSS).
      // One tet keeps the work per pixel small; compared through 16 x 16 block means.
      {"image-16384", "a 16384x16384 image of one tet", "synth:onetet",
       "camera: {azimuth: 25, elevation: 35}\nimage: {width: 16384, height: 16384}\n", true, 16, true},
  };
  return cases;
}

bool MeetsAgreement(const ImageError& e, bool reference_empty) {
  const bool covers_as_declared = reference_empty ? e.covered_by_reference == 0 : e.covered_by_reference > 0;
  return covers_as_declared && e.rmse < 0.5 / 255 && e.frac_over_2 <= 0.001 && e.lost == 0;
}

namespace {

struct Rendered {
  Image image;  // block means when the case compares blocks
  FrameStats stats;
  std::size_t bytes = 0, estimate = 0, peak_rss = 0;
  double seconds = 0;
};

// Throws RefusedError (before the frame allocates) when the estimate exceeds the limit.
// `estimate_out` (if given) receives the estimate even when the frame is refused.
Rendered RenderOnce(const std::string& algorithm, const Mesh& mesh, const Scene& scene, std::size_t memory_limit,
                    int block, std::size_t* estimate_out = nullptr) {
  const RendererOptions options = RendererOptions::FromScene(scene);
  auto r = MakeRenderer(algorithm, options);
  const auto integrator = MakeIntegrator(scene.integrator, scene.tf, scene.source);
  r->Prepare(mesh);
  const FrameInput frame = MakeFrameInput(scene, mesh, *integrator);
  const MemoryEstimate estimate = EstimateFrameMemory(algorithm, options, r->Memory(), mesh, frame.view);
  if (estimate_out) *estimate_out = estimate.Total();
  CheckMemoryLimit(algorithm, estimate, memory_limit);
  Rendered out;
  out.estimate = estimate.Total();
  ResetPeakRss();
  Image image(frame.view.width, frame.view.height);
  r->PrepareFrame(frame);
  Stopwatch clock;
  r->Render(frame, image, out.stats);
  out.seconds = clock.Seconds();
  out.peak_rss = PeakRssBytes();
  out.bytes = r->Memory().TotalPeak();
  r.reset();  // the renderer's per-pixel structures go before the block means are made
  out.image = block > 1 ? BlockMeans(image, block) : std::move(image);
  return out;
}

// The reference image of a case (block means where the case compares blocks), rendered once per
// process and memory limit.
const Image& ReferenceImage(const StabilityCase& c, const Mesh& mesh, const Scene& scene, std::size_t memory_limit) {
  static std::mutex mutex;
  static std::map<std::pair<std::string, std::size_t>, std::unique_ptr<Image>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto& img = cache[{c.name, memory_limit}];
  if (!img) img = std::make_unique<Image>(RenderOnce("reference", mesh, scene, memory_limit, c.compare_block).image);
  return *img;
}

}  // namespace

StabilityResult RunStabilityCase(const StabilityCase& c, const std::string& algorithm,
                                 const std::vector<std::string>& overrides) {
  return RunStabilityCase(c, algorithm, overrides, DefaultMemoryLimit());
}

StabilityResult RunStabilityCase(const StabilityCase& c, const std::string& algorithm,
                                 const std::vector<std::string>& overrides, std::size_t memory_limit) {
  StabilityResult r;
  r.case_name = c.name;
  r.algorithm = algorithm;
  r.memory_limit = memory_limit;
  r.compare_block = c.compare_block;
  try {
    const Mesh mesh = MakeSynthMesh(c.mesh.substr(6));
    const Scene ref_scene = SceneFromYaml(c.scene, c.name);
    std::string yaml = c.scene;
    for (const auto& o : overrides) {
      const auto eq = o.find('=');
      yaml += o.substr(0, eq) + ": " + o.substr(eq + 1) + "\n";  // top-level keys only
    }
    const Scene scene = SceneFromYaml(yaml, c.name);
    r.precision = ToString(scene.precision);
    r.degenerate = ToString(scene.degenerate);
    const Image* ref = nullptr;
    try {
      ref = &ReferenceImage(c, mesh, ref_scene, memory_limit);
    } catch (const RefusedError& e) {
      throw RefusedError(std::string("its reference is refused: ") + e.what());
    }
    const Rendered got = RenderOnce(algorithm, mesh, scene, memory_limit, c.compare_block, &r.estimate_bytes);
    r.completed = true;
    r.estimate_bytes = got.estimate;
    r.peak_rss_bytes = got.peak_rss;
    r.rays = got.stats.rays;
    r.rays_lost = got.stats.rays_lost;
    r.degenerate_events = got.stats.DegenerateTotal();
    r.face_crossings = got.stats.face_crossings;
    if (const auto it = got.stats.degenerate.find("step_bound"); it != got.stats.degenerate.end())
      r.step_bounded = it->second;
    r.frame_seconds = got.seconds;
    r.bytes_total = got.bytes;
    r.error = CompareImages(got.image, *ref, scene.background);
    r.agrees = MeetsAgreement(r.error, c.reference_empty);
  } catch (const RefusedError& e) {
    r.refused = true;
    r.failure = e.what();
  } catch (const std::exception& e) {
    r.failure = e.what();
  }
  return r;
}

Image BlockMeans(const Image& image, int block) {
  if (block <= 1) return image;
  const int w = (image.width() + block - 1) / block, h = (image.height() + block - 1) / block;
  Image out(w, h);
  std::vector<double> sum(static_cast<std::size_t>(w) * 4);
  for (int by = 0; by < h; ++by) {
    std::fill(sum.begin(), sum.end(), 0.0);
    const int y0 = by * block, y1 = std::min(image.height(), y0 + block);
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < image.width(); ++x) {
        const Pixel& p = image.At(x, y);
        double* s = &sum[static_cast<std::size_t>(x / block) * 4];
        s[0] += p.r, s[1] += p.g, s[2] += p.b, s[3] += p.a;
      }
    for (int bx = 0; bx < w; ++bx) {
      const int x0 = bx * block, x1 = std::min(image.width(), x0 + block);
      const double n = double(x1 - x0) * (y1 - y0);
      const double* s = &sum[static_cast<std::size_t>(bx) * 4];
      out.At(bx, by) = {float(s[0] / n), float(s[1] / n), float(s[2] / n), float(s[3] / n)};
    }
  }
  return out;
}

std::string StabilityCsvHeader() {
  return "case,algorithm,precision,degenerate,completed,refused,agrees,rmse_255,max_error_255,share_over_2_255,"
         "pixels_lost,rays,rays_lost,degenerate_events,face_crossings,frame_s,bytes_total,estimate_bytes,"
         "memory_limit_bytes,peak_rss_bytes,compare_block,failure";
}

std::string StabilityCsvRow(const StabilityResult& r) {
  char buf[512];
  std::snprintf(buf, sizeof buf, "%s,%s,%s,%s,%d,%d,%d,%.4f,%.3f,%.6f,%llu,%llu,%llu,%llu,%llu,%.6f,%zu,%zu,%zu,%zu,%d,",
                r.case_name.c_str(), r.algorithm.c_str(), r.precision.c_str(), r.degenerate.c_str(), r.completed,
                r.refused, r.agrees,
                r.error.rmse * 255, r.error.max_error * 255, r.error.frac_over_2,
                static_cast<unsigned long long>(r.error.lost), static_cast<unsigned long long>(r.rays),
                static_cast<unsigned long long>(r.rays_lost), static_cast<unsigned long long>(r.degenerate_events),
                static_cast<unsigned long long>(r.face_crossings), r.frame_seconds, r.bytes_total, r.estimate_bytes,
                r.memory_limit, r.peak_rss_bytes, r.compare_block);
  std::string failure = r.failure;
  for (char& ch : failure)
    if (ch == ',' || ch == '\n' || ch == '"') ch = ';';
  return buf + failure;
}

}  // namespace tetcast
