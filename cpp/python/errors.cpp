// The core's errors as Python exceptions, with the messages the CLI prints after "tetcast: error:"
// and "tetcast: refused:". TetcastError is a ValueError: like a bad array, a bad mesh or scene is
// a bad value the caller passed in.
#include <nanobind/nanobind.h>

#include "bindings.h"
#include "core/error.h"

namespace nb = nanobind;

namespace tetcast::python {

void BindErrors(nb::module_& m) {
  nb::exception<InputError>(m, "TetcastError", PyExc_ValueError);
  nb::exception<RefusedError>(m, "RefusedError", PyExc_RuntimeError);
}

}  // namespace tetcast::python
