// Reading numpy arrays handed to the module: the dtype, shape and layout checks that turn a bad
// array into a ValueError naming the argument, before any of it reaches the core.
#pragma once

#include <nanobind/ndarray.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace tetcast::python {

// Any CPU array, whatever its dtype and strides: the checks below are ours, so that a wrong array
// is named in the message instead of failing nanobind's overload matching with a TypeError.
using AnyArray = nanobind::ndarray<nanobind::ro, nanobind::device::cpu>;

// "float64", "int32", ... for messages.
std::string DtypeName(const AnyArray& a);

// Throws ValueError unless `a` has `ndim` dimensions, dimension 1 equal to `columns` (when ndim is
// 2 and columns > 0) and C-contiguous layout (the layout the core's arrays have, read in one pass).
void CheckShapeAndLayout(const AnyArray& a, const char* name, std::size_t ndim, std::size_t columns,
                         const char* expected);

// The array's values as doubles (float64 or float32; anything else is a ValueError). NaN is let
// through: the core's validation names the vertex.
std::vector<double> ReadReals(const AnyArray& a, const char* name);

// The array's values as vertex indices in [0, vertices) (any integer dtype; anything else, or an
// index out of range, is a ValueError naming the row and column).
std::vector<uint32_t> ReadIndices(const AnyArray& a, const char* name, std::size_t vertices);

}  // namespace tetcast::python
