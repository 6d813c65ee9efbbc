#pragma once
// The spaces of kerb/spaces.py (Box, Discrete), made from C++ descriptions.
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

namespace kerb::python {

namespace py = pybind11;

inline py::object box(const std::vector<double>& low, const std::vector<double>& high, const std::vector<py::ssize_t>& shape,
                      const char* dtype) {
  py::array_t<double> lo(static_cast<py::ssize_t>(low.size()), low.data()), hi(static_cast<py::ssize_t>(high.size()), high.data());
  return py::module_::import("kerb.spaces").attr("Box")(lo.reshape(shape), hi.reshape(shape), py::tuple(py::cast(shape)), dtype);
}

inline py::object box(double low, double high, const std::vector<py::ssize_t>& shape, const char* dtype) {
  py::ssize_t n = 1;
  for (auto s : shape) n *= s;
  return box(std::vector<double>(static_cast<std::size_t>(n), low), std::vector<double>(static_cast<std::size_t>(n), high),
             shape, dtype);
}

inline py::object discrete(int n) { return py::module_::import("kerb.spaces").attr("Discrete")(n); }

}  // namespace kerb::python
