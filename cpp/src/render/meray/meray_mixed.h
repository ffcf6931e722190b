// ME-Ray's and EME-Ray's instantiations for meshes with hexahedra (meray_mixed.cpp). Their registry
// factories (meray.cpp, emeray.cpp) hand a mesh with hexahedra to these and a tetrahedral mesh to
// the tet instantiation (render/frame/by_cell_type.h), so the same name renders both.
#pragma once

#include <memory>

#include "render/frame/renderer.h"

namespace tetcast {

std::unique_ptr<Renderer> MakeMeRayMixedRenderer(const RendererOptions& options);
std::unique_ptr<Renderer> MakeEmeRayMixedRenderer(const RendererOptions& options);

}  // namespace tetcast
