#pragma once
// The envs the Python module makes by name, each behind env::Env so that one wrapper and the
// vector env serve them all:
//   CarRacing-v3            96x96x3 RGB frames, as Gymnasium's (preprocess=True: the report's
//                           pipeline, (frame_stack, 84, 84) gray, with frame_skip and zoom_frames)
//   Pendulum-v1             float32 (3,)
//   Hopper-v4, Walker2d-v4, HalfCheetah-v4, Ant-v4   float32 observations
#include <memory>
#include <string>

#include <pybind11/pybind11.h>

#include "env/core/env.h"

namespace kerb::python {

namespace py = pybind11;

// Throws ValueError naming the known envs, TypeError naming an unknown keyword.
std::unique_ptr<env::Env> make_env(const std::string& name, const py::kwargs& kw);
std::string env_names();

}  // namespace kerb::python
