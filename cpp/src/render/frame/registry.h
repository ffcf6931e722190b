// The registry of renderers by name. The same names are used in configs, benchmark case names,
// result columns and the paper. An entry carries everything the rest of the program asks of a
// renderer, so that adding one is its own folder (or file) and one line of the list in
// registry.cpp (docs/renderers.md).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "render/frame/frame_memory_model.h"
#include "render/frame/renderer.h"

namespace tetcast {

struct RendererInfo {
  std::string name;
  std::string description;
  bool from_thesis;  // one of the thesis's renderers (as published) rather than tetcast's own
  std::function<std::unique_ptr<Renderer>(const RendererOptions&)> make;  // nullptr: not in this build
  FrameMemoryModel frame_memory;  // its frame's bytes beyond Prepare's, for the memory limit
  bool renders_hexahedra;         // false: it refuses meshes with hexahedra (render/frame/tets_only.h)
};

const std::vector<RendererInfo>& Renderers();
// The entry of `name`, or nullptr for a name not registered.
const RendererInfo* FindRenderer(const std::string& name);
// False for a registered name whose implementation is not in this build yet.
bool IsAvailable(const std::string& name);
// Throws InputError naming the unknown algorithm and the known ones.
std::unique_ptr<Renderer> MakeRenderer(const std::string& name, const RendererOptions& options);
// The entry of `name`; throws InputError as MakeRenderer does for a name not registered.
const RendererInfo& RendererNamed(const std::string& name);

// A renderer registered from outside the list (a test's own renderer) for the lifetime of this
// object, after the listed ones. Registering a name that is already taken throws std::logic_error.
class ScopedRendererRegistration {
 public:
  explicit ScopedRendererRegistration(RendererInfo info);
  ~ScopedRendererRegistration();
  ScopedRendererRegistration(const ScopedRendererRegistration&) = delete;
  ScopedRendererRegistration& operator=(const ScopedRendererRegistration&) = delete;

 private:
  std::string name_;
};

}  // namespace tetcast
