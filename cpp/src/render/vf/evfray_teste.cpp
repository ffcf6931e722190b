// `evfray-teste`: the thesis's "Teste" (chapter 8), EVF-Ray with its entry tetrahedron pinned.
//
// Each run, instead of walking, repeats the step in its entry tet as many times as the real ray
// crosses faces, so its vertex and face reads hit the cache after the first: EVF-Ray minus Teste
// is what the memory hierarchy costs. The image is wrong on purpose. The crossing counts come from
// a normal EVF-Ray run of the same frame done in PrepareFrame (untimed) and kept per run (one per
// pixel on a convex mesh, more for a pixel whose ray re-enters), indexed by visible face: that
// list is part of Teste's memory (teste_counts). Everything else, from visibility to the run
// compositor, is EVF-Ray's own code (evfray_kernel.h, evfray_frame.h).
#include <algorithm>

#include "render/vf/evfray_frame.h"

namespace tetcast {
namespace {

template <typename Real>
class EvfRayTesteRenderer final : public Renderer {
 public:
  explicit EvfRayTesteRenderer(const RendererOptions& o) : options_(o) {}
  std::string Name() const override { return "evfray-teste"; }

  void Prepare(const Mesh& mesh) override { evf::PrepareTetKernel(kernel_, mesh, options_, "evfray-teste", ledger_); }

  // The calibration: a normal EVF-Ray frame, keeping only each run's crossing count.
  void PrepareFrame(const FrameInput& frame) override {
    const int threads = std::max(1, options_.threads);
    evf::SelectSubsetIfAsked(kernel_, frame, options_);
    kernel_.BeginFrame(frame);
    std::vector<std::vector<uint32_t>> per_face(kernel_.NumVisible());
    kernel_.template TraceAll<false>(
        threads, WorkSplit::kVisibleFaces, [&](std::size_t, uint32_t) { return frame.max_steps_per_ray; },
        [&](int, std::size_t face, uint32_t, std::size_t, const evf::RunResult& r, const RayAccumulator&) {
          per_face[face].push_back(r.crossings);  // each face is traced by one worker, in pixel order
        });
    FrameStats discard;
    kernel_.CollectStats(discard);
    offsets_.assign(per_face.size() + 1, 0);
    for (std::size_t f = 0; f < per_face.size(); ++f)
      offsets_[f + 1] = offsets_[f] + static_cast<uint32_t>(per_face[f].size());
    counts_.resize(offsets_.back());
    for (std::size_t f = 0; f < per_face.size(); ++f)
      std::copy(per_face[f].begin(), per_face[f].end(), counts_.begin() + offsets_[f]);
    calibrated_ = true;
  }

  void Render(const FrameInput& frame, Image& image, FrameStats& stats) override {
    if (!calibrated_) PrepareFrame(frame);  // a caller that skipped PrepareFrame
    const int threads = std::max(1, options_.threads);
    kernel_.BeginFrame(frame);  // the same visible faces in the same order as the calibration
    if (offsets_.size() != kernel_.NumVisible() + 1)
      throw std::logic_error("evfray-teste: PrepareFrame was given another frame than Render");
    out_.Reset(frame.view.width, frame.view.height, SharingOf(threads, false));
    // Always by visible-face groups: the calibration counts are kept per face in pixel order.
    kernel_.template TraceAll<true>(
        threads, WorkSplit::kVisibleFaces,
        [&](std::size_t face, uint32_t run) -> long {
          const uint32_t k = offsets_[face] + run;
          return k < offsets_[face + 1] ? counts_[k] : 0;
        },
        [&](int worker, std::size_t, uint32_t, std::size_t p, const evf::RunResult& r, const RayAccumulator& acc) {
          out_.Add(image, p, r, acc, kernel_.GetWorker(worker).n);
        });
    evf::FinishTracedFrame(kernel_, out_, options_, frame, image, stats, ledger_);
    ledger_.Set("teste_counts", (offsets_.size() + counts_.size()) * sizeof(uint32_t), true);
  }

 private:
  RendererOptions options_;
  evf::Kernel<Real> kernel_;
  evf::RunOutput out_;
  std::vector<uint32_t> offsets_, counts_;
  bool calibrated_ = false;
};

}  // namespace

std::unique_ptr<Renderer> MakeEvfRayTesteRenderer(const RendererOptions& o) {
  if (o.precision == Precision::kDouble) return std::make_unique<EvfRayTesteRenderer<double>>(o);
  return std::make_unique<EvfRayTesteRenderer<float>>(o);
}

// EVF-Ray's frame and the crossing counts of the calibration (about two per pixel).
FrameBytes EvfRayTesteFrameBytes(const RendererOptions&, const ScreenFootprint& f, const MemoryLedger& prepared) {
  return {MeshFrameBytes(prepared),
          RunCompositorFrameBytes(f, 0.5) + BytesPerPixel(2.0 * sizeof(uint32_t), f.image_pixels)};
}

}  // namespace tetcast
