#pragma once
// numpy at the boundary: actions are read in place when they already are a contiguous array of the
// right dtype (converted once otherwise); observations leave as fresh arrays (one copy of the
// env's buffer, so an array a caller keeps never changes under it, as Gymnasium's never do).
#include <cstring>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

namespace kerb::python {

namespace py = pybind11;

inline std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += std::to_string(a.shape(i)) + (a.ndim() == 1 || i + 1 < a.ndim() ? "," : "");
  return s + ")";
}

inline std::string shape_text(const std::vector<py::ssize_t>& shape) {
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) s += std::to_string(shape[i]) + (shape.size() == 1 || i + 1 < shape.size() ? "," : "");
  return s + ")";
}

// `obj` as a C-contiguous array of T with exactly `shape`; throws ValueError naming the shapes.
template <class T>
py::array_t<T, py::array::c_style | py::array::forcecast> as_array(const py::handle& obj, const std::vector<py::ssize_t>& shape,
                                                                   const char* what) {
  py::array_t<T, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(obj);
  } catch (const py::error_already_set&) {
  }
  if (!a) throw py::type_error(std::string(what) + " must be array-like of numbers, got " + std::string(py::str(py::type::of(obj))));
  bool ok = a.ndim() == static_cast<py::ssize_t>(shape.size());
  for (std::size_t i = 0; ok && i < shape.size(); ++i) ok = a.shape(i) == shape[i];
  if (!ok) throw py::value_error(std::string(what) + " must have shape " + shape_text(shape) + ", got " + shape_text(a));
  return a;
}

template <class T>
py::array_t<T> copy_out(const T* data, const std::vector<py::ssize_t>& shape) {
  py::array_t<T> a(shape);
  std::memcpy(a.mutable_data(), data, static_cast<std::size_t>(a.size()) * sizeof(T));
  return a;
}

// A reset seed: None or a non-negative int (bool refused); TypeError/ValueError otherwise.
inline std::optional<std::uint64_t> seed_of(const py::object& seed) {
  if (seed.is_none()) return std::nullopt;
  if (!py::isinstance<py::int_>(seed) || py::isinstance<py::bool_>(seed))
    throw py::type_error("seed must be an int or None, got " + std::string(py::str(py::type::of(seed).attr("__name__"))));
  const long long v = seed.cast<long long>();
  if (v < 0) throw py::value_error("seed must be >= 0, got " + std::to_string(v));
  return static_cast<std::uint64_t>(v);
}

}  // namespace kerb::python
