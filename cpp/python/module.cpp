// tetcast._core: the C++ library as a Python extension. The public API is the pure-Python
// package around it (python/tetcast/), which documents every function.
#include "bindings.h"

NB_MODULE(_core, m) {
  m.doc() = "tetcast's C++ core (meshes, scenes, renderers); use the tetcast package, not this module";
  tetcast::python::BindErrors(m);
  tetcast::python::BindMesh(m);
  tetcast::python::BindRender(m);
}
