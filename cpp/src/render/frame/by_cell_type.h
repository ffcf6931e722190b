// One registry name, two implementations: the renderer's own tetrahedral code for a mesh of tets
// only, and its hex-capable implementation (meray/meray_mixed.h, vf/vfray.h) for a mesh with hexahedra,
// chosen when the mesh is known (Prepare). A tetrahedral mesh therefore runs exactly the code it
// ran before hexahedra existed; the indirection costs one virtual call per frame.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <utility>

#include "render/frame/renderer.h"

namespace tetcast {

class ByCellType final : public Renderer {
 public:
  using Factory = std::function<std::unique_ptr<Renderer>()>;
  ByCellType(std::string name, Factory tets, Factory mixed)
      : name_(std::move(name)), make_tets_(std::move(tets)), make_mixed_(std::move(mixed)) {}
  std::string Name() const override { return name_; }

  void Prepare(const Mesh& mesh) override {
    const bool mixed = !mesh.hexes.empty();
    if (!active_ || mixed != mixed_) active_ = mixed ? make_mixed_() : make_tets_();
    mixed_ = mixed;
    active_->Prepare(mesh);
    ledger_ = active_->Memory();
  }
  void PrepareFrame(const FrameInput& frame) override { active_->PrepareFrame(frame); }
  void Render(const FrameInput& frame, Image& image, FrameStats& stats) override {
    active_->Render(frame, image, stats);
    ledger_ = active_->Memory();
  }

 private:
  std::string name_;
  Factory make_tets_, make_mixed_;
  std::unique_ptr<Renderer> active_;
  bool mixed_ = false;
};

}  // namespace tetcast
