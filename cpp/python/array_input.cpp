#include "array_input.h"

#include <nanobind/nanobind.h>

#include <cstring>
#include <type_traits>

namespace nb = nanobind;

namespace tetcast::python {
namespace {

template <typename T>
bool Is(const AnyArray& a) {
  return a.dtype() == nb::dtype<T>();
}

template <typename T>
void ReadIndicesAs(const AnyArray& a, const char* name, std::size_t vertices, std::vector<uint32_t>& out) {
  const T* p = static_cast<const T*>(a.data());
  const std::size_t columns = a.ndim() == 2 ? a.shape(1) : 1;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const T v = p[i];
    bool negative = false;
    if constexpr (std::is_signed_v<T>) negative = v < 0;
    if (negative || static_cast<uint64_t>(v) >= vertices)
      throw nb::value_error((std::string(name) + "[" + std::to_string(i / columns) + ", " +
                             std::to_string(i % columns) + "] = " + std::to_string(v) +
                             " is not a vertex index: points has " + std::to_string(vertices) + " rows")
                                .c_str());
    out[i] = static_cast<uint32_t>(v);
  }
}

}  // namespace

std::string DtypeName(const AnyArray& a) {
  const auto d = a.dtype();
  const char* kind = d.code == static_cast<uint8_t>(nb::dlpack::dtype_code::Int)      ? "int"
                     : d.code == static_cast<uint8_t>(nb::dlpack::dtype_code::UInt)   ? "uint"
                     : d.code == static_cast<uint8_t>(nb::dlpack::dtype_code::Float)  ? "float"
                     : d.code == static_cast<uint8_t>(nb::dlpack::dtype_code::Bool)   ? "bool"
                     : d.code == static_cast<uint8_t>(nb::dlpack::dtype_code::Complex) ? "complex"
                                                                                       : "unknown";
  if (d.code == static_cast<uint8_t>(nb::dlpack::dtype_code::Bool)) return kind;
  return std::string(kind) + std::to_string(d.bits);
}

void CheckShapeAndLayout(const AnyArray& a, const char* name, std::size_t ndim, std::size_t columns,
                         const char* expected) {
  std::string shape = "(";
  for (std::size_t i = 0; i < a.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(a.shape(i));
  shape += a.ndim() == 1 ? ",)" : ")";
  if (a.ndim() != ndim || (ndim == 2 && columns > 0 && a.shape(1) != columns))
    throw nb::value_error((std::string(name) + " has shape " + shape + "; expected " + expected).c_str());
  // C order, in elements; a dimension of length 1 may have any stride (numpy's own rule), and an
  // empty array has no layout to speak of.
  if (a.size() == 0) return;
  int64_t want = 1;
  for (std::size_t i = a.ndim(); i-- > 0;) {
    if (a.shape(i) != 1 && a.stride(i) != want)
      throw nb::value_error((std::string(name) + " is not C-contiguous (a view with strides, a transpose or "
                             "a Fortran-order array); pass numpy.ascontiguousarray(" + name + ")")
                                .c_str());
    want *= static_cast<int64_t>(a.shape(i));
  }
}

std::vector<double> ReadReals(const AnyArray& a, const char* name) {
  std::vector<double> out(a.size());
  if (Is<double>(a)) {
    if (!out.empty()) std::memcpy(out.data(), a.data(), out.size() * sizeof(double));
  } else if (Is<float>(a)) {
    const float* p = static_cast<const float*>(a.data());
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = p[i];
  } else {
    throw nb::value_error((std::string(name) + " has dtype " + DtypeName(a) + "; expected float64 or float32").c_str());
  }
  return out;
}

std::vector<uint32_t> ReadIndices(const AnyArray& a, const char* name, std::size_t vertices) {
  std::vector<uint32_t> out(a.size());
  if (Is<int64_t>(a)) ReadIndicesAs<int64_t>(a, name, vertices, out);
  else if (Is<int32_t>(a)) ReadIndicesAs<int32_t>(a, name, vertices, out);
  else if (Is<uint32_t>(a)) ReadIndicesAs<uint32_t>(a, name, vertices, out);
  else if (Is<uint64_t>(a)) ReadIndicesAs<uint64_t>(a, name, vertices, out);
  else if (Is<int16_t>(a)) ReadIndicesAs<int16_t>(a, name, vertices, out);
  else if (Is<uint16_t>(a)) ReadIndicesAs<uint16_t>(a, name, vertices, out);
  else
    throw nb::value_error(
        (std::string(name) + " has dtype " + DtypeName(a) + "; expected an integer dtype (int32, int64, uint32, ...)")
            .c_str());
  return out;
}

}  // namespace tetcast::python
