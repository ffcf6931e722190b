// The frame-memory estimate is never below what a frame really uses: the renderer's memory ledger
// peak (plus the frame buffer), and the process's peak RSS growth during the frame where that can
// be measured. Over every registered renderer, every synthetic test mesh of the registry
// (mesh/synth.h) at two image sizes and every stability case; the ratios estimate / peak are
// printed as a table (min and median per renderer), so how much headroom the estimate keeps is
// visible, not only that it holds. (memory_estimate_test.cpp checks that it is not far above.)
#include <gtest/gtest.h>

#include <malloc.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <vector>

#include "measure/process_memory.h"
#include "mesh/synth.h"
#include "render/frame/memory_estimate.h"
#include "render_test_util.h"
#include "stability/stability_cases.h"

#if defined(__SANITIZE_ADDRESS__)
#define TETCAST_RSS_IS_THE_SANITIZERS 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TETCAST_RSS_IS_THE_SANITIZERS 1
#endif
#endif

namespace tetcast {
namespace {

// Below this growth the RSS of a frame is not its data: pages of renderer code touched for the
// first time, the stack, the allocator's bookkeeping and its rounding to pages make up tens to
// hundreds of KiB whatever the frame holds. Frames that grow the RSS by less are not compared.
constexpr std::size_t kRssMeasurable = std::size_t{1} << 20;

// The RSS counts whole 4 KiB pages: each large block of a frame (the frame buffer, per-pixel lists,
// accumulators) ends in a partly used page, and the stack and renderer code fault in a few more.
// The estimate counts bytes, so it is compared with the RSS growth less these 16 pages. (A single
// tet at 512 x 512 in ME-Ray grew the RSS 2.8 KiB above its exact estimate of 4.9 MiB.)
constexpr std::size_t kRssPageSlack = 16 * 4096;

// Under the sanitizers the RSS is not compared and every frame is ten times slower: the small size
// only, for the ledger (the Release run covers both).
#ifndef TETCAST_RSS_IS_THE_SANITIZERS
constexpr int kSizes[] = {64, 512};
#else
constexpr int kSizes[] = {64};
#endif

struct Frame {
  std::string what;
  std::size_t estimate = 0, ledger = 0, rss_growth = 0;
  bool rss_measured = false;
};

// One frame as `tetcast render` and `tetcast stability` make it: Prepare, the estimate, then the
// frame buffer and the frame with the peak RSS reset just before them.
Frame MeasureFrame(const std::string& algorithm, const Mesh& mesh, const Scene& scene, const std::string& what) {
  const RendererOptions options = RendererOptions::FromScene(scene);
  auto r = MakeRenderer(algorithm, options);
  const auto integrator = MakeIntegrator(scene.integrator, scene.tf, scene.source);
  r->Prepare(mesh);
  const FrameInput frame = MakeFrameInput(scene, mesh, *integrator);
  Frame f;
  f.what = what;
  f.estimate = EstimateFrameMemory(algorithm, options, r->Memory(), mesh, frame.view).Total();
  // Free heap pages go back to the system first, so that the frame's allocations show in the RSS
  // instead of reusing pages an earlier frame left resident.
  malloc_trim(0);
  const bool reset = ResetPeakRss();
  const std::size_t before = CurrentRssBytes();
  {
    Image image(frame.view.width, frame.view.height);
    FrameStats stats;
    r->PrepareFrame(frame);
    r->Render(frame, image, stats);
    f.ledger = r->Memory().TotalPeak() + image.Bytes();
  }
  const std::size_t peak = PeakRssBytes();
#ifndef TETCAST_RSS_IS_THE_SANITIZERS  // shadow memory and quarantine: the RSS is the sanitizer's
  if (reset && before > 0 && peak >= before) {
    f.rss_growth = peak - before;
    f.rss_measured = f.rss_growth >= kRssMeasurable;
  }
#else
  (void)reset, (void)before, (void)peak;
#endif
  return f;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

TEST(MemoryEstimatePeak, EstimateIsNeverBelowTheLedgerPeakOrTheRssGrowth) {
  std::vector<std::string> algorithms;
  for (const auto& r : Renderers())
    if (IsAvailable(r.name)) algorithms.push_back(r.name);
  std::map<std::string, std::vector<Frame>> frames;
  for (const std::string& a : algorithms) {
    for (const SynthInfo& m : SynthMeshes()) {
      const Mesh mesh = MakeSynthMesh(m.name);
      for (const int size : kSizes)
        for (const std::string precision : {"float", "double"}) {
          if (size > 64 && precision == "double") continue;  // the large frames for the RSS, in float: time
          const Scene scene = SceneFromYaml("camera: {azimuth: 25, elevation: 35}\nimage: {width: " +
                                            std::to_string(size) + ", height: " + std::to_string(size) +
                                            "}\nprecision: " + precision + "\n");
          frames[a].push_back(MeasureFrame(a, mesh, scene, m.name + " " + std::to_string(size) + " " + precision));
        }
    }
    for (const StabilityCase& c : StabilityCases()) {
      if (c.large) continue;  // refused or gigabytes: the refusal is memory_estimate_test.cpp's
      const Mesh mesh = MakeSynthMesh(c.mesh.substr(6));
      frames[a].push_back(MeasureFrame(a, mesh, SceneFromYaml(c.scene, c.name), "stability " + c.name));
    }
  }
  std::printf("\n%-13s %6s %10s %10s %6s %10s %10s\n", "renderer", "frames", "est/ledger", "", "rss", "est/rss", "");
  std::printf("%-13s %6s %10s %10s %6s %10s %10s\n", "", "", "min", "median", "frames", "min", "median");
  for (const std::string& a : algorithms) {
    std::vector<double> ledger_ratio, rss_ratio;
    for (const Frame& f : frames[a]) {
      SCOPED_TRACE(a + " on " + f.what);
      EXPECT_GE(f.estimate, f.ledger) << "estimate below the ledger peak plus the frame buffer";
      ledger_ratio.push_back(double(f.estimate) / double(f.ledger));
      if (f.rss_measured) {
        EXPECT_GE(f.estimate + kRssPageSlack, f.rss_growth) << "estimate below the frame's peak RSS growth";
        rss_ratio.push_back(double(f.estimate) / double(f.rss_growth));
      }
    }
    const double min_ledger = *std::min_element(ledger_ratio.begin(), ledger_ratio.end());
    const double min_rss = rss_ratio.empty() ? 0 : *std::min_element(rss_ratio.begin(), rss_ratio.end());
    std::printf("%-13s %6zu %10.2f %10.2f %6zu %10.2f %10.2f\n", a.c_str(), frames[a].size(), min_ledger,
                Median(ledger_ratio), rss_ratio.size(), min_rss, Median(rss_ratio));
    // Read by the workflow's reliability table (analysis/reliability.py) from --gtest_output=json.
    RecordProperty(a + "_frames", std::to_string(frames[a].size()));
    RecordProperty(a + "_estimate_over_ledger_min", std::to_string(min_ledger));
    RecordProperty(a + "_estimate_over_ledger_median", std::to_string(Median(ledger_ratio)));
    RecordProperty(a + "_rss_frames", std::to_string(rss_ratio.size()));
    RecordProperty(a + "_estimate_over_rss_min", std::to_string(min_rss));
    RecordProperty(a + "_estimate_over_rss_median", std::to_string(rss_ratio.empty() ? 0.0 : Median(rss_ratio)));
  }
#ifndef TETCAST_RSS_IS_THE_SANITIZERS
  // The comparison with the RSS must have happened somewhere, or it proves nothing: the 512 x 512
  // frames grow it by megabytes (the frame buffer alone is 4 MiB).
  std::size_t measured = 0;
  for (const auto& [a, fs] : frames)
    for (const Frame& f : fs) measured += f.rss_measured;
  if (ResetPeakRss()) EXPECT_GT(measured, 0u) << "no frame grew the RSS measurably";
#endif
}

}  // namespace
}  // namespace tetcast
