# `cmake --install`: the libraries (exported as Kerb::util, Kerb::env, Kerb::optim, Kerb::nn, Kerb::ppo,
# Kerb::dqn, Kerb::studies), their headers under include/kerb/, the commands, the data files under
# share/kerb/ (MuJoCo models, PPO recipes, study files), and KerbConfig.cmake with its version
# file; and `cpack -G DEB`, a Debian package that depends on the Debian packages Kerb uses.
include(CMakePackageConfigHelpers)

set(KERB_INSTALL_CMAKE ${CMAKE_INSTALL_LIBDIR}/cmake/Kerb)
set(KERB_INSTALL_DATA ${CMAKE_INSTALL_DATADIR}/kerb)

foreach(t util env optim nn ppo dqn studies)
  set_target_properties(kerb_${t} PROPERTIES EXPORT_NAME ${t})
endforeach()
install(TARGETS kerb_util kerb_env kerb_optim kerb_nn kerb_ppo kerb_dqn kerb_studies kerb_flags EXPORT KerbTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/kerb)
install(EXPORT KerbTargets NAMESPACE Kerb:: DESTINATION ${KERB_INSTALL_CMAKE})
install(TARGETS ppo-train ppo-eval dqn-train dqn-eval study carracing locomotion RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

foreach(dir util env optim ppo dqn studies)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/kerb/${dir}
    FILES_MATCHING PATTERN "*.h" PATTERN "tools" EXCLUDE PATTERN "apps" EXCLUDE)
endforeach()
install(FILES ${KERB_GENERATED_DIR}/kerb/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/kerb/kerb)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/env/mujoco/models/ DESTINATION ${KERB_INSTALL_DATA}/models)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/ppo/recipes/ DESTINATION ${KERB_INSTALL_DATA}/recipes)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/studies/ DESTINATION ${KERB_INSTALL_DATA}/studies
  FILES_MATCHING PATTERN "*.yaml" PATTERN "apps" EXCLUDE)

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/KerbConfig.cmake.in
  ${CMAKE_BINARY_DIR}/KerbConfig.cmake INSTALL_DESTINATION ${KERB_INSTALL_CMAKE} PATH_VARS KERB_INSTALL_DATA)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/KerbConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/KerbConfig.cmake ${CMAKE_BINARY_DIR}/KerbConfigVersion.cmake
  DESTINATION ${KERB_INSTALL_CMAKE})

# The Debian package. Its dependencies are the runtime packages of Kerb's build dependencies, and
# the -dev packages a program that links the static libraries needs.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME kerb)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "Kerb developers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Continuous-control RL in C++: CarRacing, MuJoCo locomotion, PPO, policy-collapse studies")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_DEPENDS
  "libbox2d-dev (>= 2.4), libeigen3-dev (>= 3.4), libopencv-dev (>= 4.6), libnlopt-cxx-dev, libyaml-cpp-dev, nlohmann-json3-dev, libfmt-dev, libgif-dev, zlib1g-dev, libboost-dev (>= 1.74), libdnnl-dev (>= 2.6), libmujoco-dev (>= 2.2), libqhull-dev, libosmesa6-dev, libgomp1")
include(CPack)
