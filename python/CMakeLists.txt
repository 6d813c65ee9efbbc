# The Python module `kerb`: pybind11 over env/, built into build/python/kerb/ next to the package's
# Python files, so `PYTHONPATH=build/python python3 -c "import kerb"` works from the build tree.
find_package(Python3 COMPONENTS Interpreter Development REQUIRED)
find_package(pybind11 CONFIG REQUIRED)

# NO_EXTRAS: no link-time optimisation (a serial LTO pass of minutes on 2 cores, for glue code).
pybind11_add_module(_kerb MODULE NO_EXTRAS src/module.cpp src/carracing.cpp src/locomotion.cpp src/envs.cpp src/vector.cpp)
target_link_libraries(_kerb PRIVATE kerb_env)
set_target_properties(kerb_env kerb_util PROPERTIES POSITION_INDEPENDENT_CODE ON)  # linked into a shared module
target_include_directories(_kerb PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
set(KERB_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
set_target_properties(_kerb PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${KERB_PYTHON_DIR}/kerb)
foreach(f __init__.py spaces.py gym.py)
  configure_file(kerb/${f} ${KERB_PYTHON_DIR}/kerb/${f} COPYONLY)
endforeach()

# pytest through the interpreter the module was built for (tests/python.md: Debian's, on these machines).
add_test(NAME python.pytest
  COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
set_tests_properties(python.pytest PROPERTIES LABELS "unit;python"
  ENVIRONMENT "PYTHONPATH=${KERB_PYTHON_DIR};KERB_VECTORS_DIR=${PROJECT_SOURCE_DIR}/tests/data/gymnasium-vectors;KERB_MUJOCO_VECTORS_DIR=${PROJECT_SOURCE_DIR}/tests/data/mujoco-vectors")
