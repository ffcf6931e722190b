// `evfray`: EVF-Ray, the enhanced VF-Ray of the thesis's chapter 6.
//
// Visible-face driven like VF-Ray (thesis chapter 5), with the GPU version's data: vertList,
// tetList, conTet (the neighbour through each face), the external faces, compFaceTet and
// computedFaces; no Use-sets. The exit face is found by projecting the entry tet's opposite vertex
// onto the entry face (2D tests only), and a ray through an edge or vertex is perturbed for that
// one decision. The kernel (evfray_kernel.h) and what is done around it (evfray_frame.h) are shared
// with the chapter-8 variant `evfray-teste`.
//
// What tetcast adds to the published method, so that it is correct on every mesh: a pixel's runs
// (one per entry into the mesh) are composited in depth order by the run compositor (the
// authors' code overwrites them on meshes with holes), computedFaces grows as needed (theirs has
// 512 slots), and every walk is bounded (theirs can loop around four tets sharing an edge).
#include <algorithm>

#include "render/frame/frame_part.h"
#include "render/vf/evfray_frame.h"

namespace tetcast {
namespace {

template <typename Real>
class EvfRayRenderer final : public Renderer {
 public:
  explicit EvfRayRenderer(const RendererOptions& o) : options_(o) {}
  std::string Name() const override { return "evfray"; }

  void Prepare(const Mesh& mesh) override { evf::PrepareTetKernel(kernel_, mesh, options_, "evfray", ledger_); }

  // With a visible-face subset (the thesis's 32-face study), choose it before the timed frame.
  void PrepareFrame(const FrameInput& frame) override { evf::SelectSubsetIfAsked(kernel_, frame, options_); }

  void Render(const FrameInput& frame, Image& image, FrameStats& stats) override {
    FramePart* const part = options_.part;
    const int threads = part ? 1 : std::max(1, options_.threads);  // a process's part of a frame is one thread's
    kernel_.BeginFrame(frame);
    const WorkSplit split = options_.work_split;
    const bool tiles = split == WorkSplit::kImageTiles;
    out_.Reset(frame.view.width, frame.view.height, SharingOf(threads, tiles), part && !tiles ? part : nullptr);
    kernel_.template TraceAll<false>(
        threads, split, [&](std::size_t, uint32_t) { return frame.max_steps_per_ray; },
        [&](int worker, std::size_t, uint32_t, std::size_t p, const evf::RunResult& r, const RayAccumulator& acc) {
          out_.Add(image, p, r, acc, kernel_.GetWorker(worker).n);
        });
    evf::FinishTracedFrame(kernel_, out_, options_, frame, image, stats, ledger_);
  }

 private:
  RendererOptions options_;
  evf::Kernel<Real> kernel_;
  evf::RunOutput out_;
};

}  // namespace

std::unique_ptr<Renderer> MakeEvfRayRenderer(const RendererOptions& o) {
  if (o.precision == Precision::kDouble) return std::make_unique<EvfRayRenderer<double>>(o);
  return std::make_unique<EvfRayRenderer<float>>(o);
}

// Four bits of ray flags per pixel and the run compositor.
FrameBytes EvfRayFrameBytes(const RendererOptions&, const ScreenFootprint& f, const MemoryLedger& prepared) {
  return {MeshFrameBytes(prepared), RunCompositorFrameBytes(f, 0.5)};
}

}  // namespace tetcast
