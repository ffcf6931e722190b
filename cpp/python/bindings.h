// The pieces of the tetcast._core module, one per file, registered by module.cpp.
#pragma once

#include <nanobind/nanobind.h>

namespace tetcast::python {

void BindErrors(nanobind::module_& m);
void BindMesh(nanobind::module_& m);
void BindRender(nanobind::module_& m);

}  // namespace tetcast::python
