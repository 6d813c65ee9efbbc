# kerb_util: what every part of Kerb uses and none owns: atomic file writes and gzipped reads, the
# config key registry, the learners' subnormal mode, the run directory's shared files and progress line, the CSV table, order statistics (quantiles, IQM), checksums and the checksummed binary reader/writer, line and bar plots, and the
# provenance (commit, library versions) written beside every result. At the bottom of the graph:
# it depends on no other Kerb library.
add_library(kerb_util file_io.cpp csv_table.cpp binary_io.cpp plot.cpp provenance.cpp config_registry.cpp
  run_files.cpp subnormals.cpp)
target_include_directories(kerb_util PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/kerb>)
target_link_libraries(kerb_util PUBLIC opencv_core fmt::fmt PRIVATE kerb_flags OpenMP::OpenMP_CXX yaml-cpp ZLIB::ZLIB opencv_imgproc
  opencv_imgcodecs Eigen3::Eigen box2d::box2d mujoco::mujoco)
# The commit the binaries are built from, refreshed at every build (util/provenance.h).
set(KERB_BUILD_INFO ${CMAKE_BINARY_DIR}/generated/kerb_build_info.h)
add_custom_target(kerb_build_info
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${KERB_BUILD_INFO} -P ${PROJECT_SOURCE_DIR}/cmake/KerbBuildInfo.cmake
  BYPRODUCTS ${KERB_BUILD_INFO} COMMENT "" VERBATIM)
add_dependencies(kerb_util kerb_build_info)
target_include_directories(kerb_util PRIVATE ${CMAKE_BINARY_DIR}/generated)
