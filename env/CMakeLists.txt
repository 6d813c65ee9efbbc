# kerb_env: CarRacing-v3 (track, car, contacts, rendering). Knows nothing of learning.
add_library(kerb_env
  numpy_rng.cpp
  track.cpp
  action.cpp
  car_dynamics.cpp
  raster.cpp
  render.cpp
  car_racing.cpp
  pure_pursuit.cpp
  file_io.cpp
  wrappers.cpp
  carracing_agent_env.cpp
  pendulum.cpp
  vector_env.cpp
  video.cpp
)
target_include_directories(kerb_env PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kerb_env
  PUBLIC box2d::box2d opencv_core Threads::Threads OpenMP::OpenMP_CXX
  PRIVATE kerb_flags opencv_imgproc opencv_imgcodecs opencv_videoio GIF::GIF nlohmann_json::nlohmann_json)
# numpy does not fuse multiply-add; neither may we, or tracks stop matching Gymnasium's.
set_source_files_properties(numpy_rng.cpp track.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
# GCC 12's -O3 makes the rasteriser's row loops slower: frames 3% faster at -O2, pixel for pixel the
# same (A/B over 3,000 recorded frames, 2026-12-16). Placed last, this -O2 overrides the -O3 of a
# Release build.
set_source_files_properties(raster.cpp PROPERTIES COMPILE_OPTIONS "$<$<CONFIG:Release>:-O2>")

add_executable(carracing tools/carracing.cpp)
target_link_libraries(carracing PRIVATE kerb_env kerb_flags CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json
  opencv_imgcodecs opencv_imgproc opencv_highgui)
