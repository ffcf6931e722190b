// The registry of renderers by name. The same names are used in configs, benchmark case names,
// result columns and the paper.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "render/frame/renderer.h"

namespace tetcast {

struct RendererInfo {
  std::string name;
  std::string description;
  bool from_thesis;  // one of the thesis's renderers (as published) rather than tetcast's own
  std::function<std::unique_ptr<Renderer>(const RendererOptions&)> make;
};

const std::vector<RendererInfo>& Renderers();
// False for a registered name whose implementation is not in this build yet.
bool IsAvailable(const std::string& name);
// Throws InputError naming the unknown algorithm and the known ones.
std::unique_ptr<Renderer> MakeRenderer(const std::string& name, const RendererOptions& options);

}  // namespace tetcast
