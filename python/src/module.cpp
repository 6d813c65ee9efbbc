// The extension module kerb._kerb; the package kerb (kerb/__init__.py) re-exports it.
#include "bindings.h"

PYBIND11_MODULE(_kerb, m) {
  m.doc() = "Kerb's environments in C++: CarRacing-v3, Pendulum-v1 and Gymnasium's v4 MuJoCo tasks";
  kerb::python::bind_carracing(m);
  kerb::python::bind_locomotion(m);
  kerb::python::bind_env(m);
  kerb::python::bind_vector(m);
}
