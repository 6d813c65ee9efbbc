#pragma once
// One function per part of the module; module.cpp calls them all.
#include <pybind11/pybind11.h>

namespace kerb::python {

namespace py = pybind11;

void bind_carracing(py::module_& m);
void bind_locomotion(py::module_& m);
void bind_env(py::module_& m);  // kerb.make(name): any env of envs.h, one at a time
void bind_vector(py::module_& m);

// An int action in [0, n) from an int or a 0-d integer array; TypeError/ValueError otherwise.
int discrete_action(const py::handle& action, int n);

}  // namespace kerb::python
