# kerb_env: the environments. Knows nothing of learning.
#   core/       the Env interface, numpy's random stream, vector envs, scoring episodes, videos
#   carracing/  CarRacing-v3 (track, Box2D car and contacts, rasteriser) and the report's pixel pipeline
#   pendulum/   Pendulum-v1
#   mujoco/     Gymnasium's v4 locomotion tasks on MuJoCo 2.2.2, with Kerb's own model files
add_library(kerb_env
  core/env.cpp
  core/action_csv.cpp
  core/numpy_rng.cpp
  core/ziggurat_tables.cpp
  core/data_dir.cpp
  core/vector_env.cpp
  core/episodes.cpp
  core/episode_trace.cpp
  core/video.cpp
  core/gif_palette.cpp
  carracing/track.cpp
  carracing/action.cpp
  carracing/car_dynamics.cpp
  carracing/raster.cpp
  carracing/render.cpp
  carracing/car_racing.cpp
  carracing/pure_pursuit.cpp
  carracing/wrappers.cpp
  carracing/carracing_agent_env.cpp
  carracing/tile_skips.cpp
  pendulum/pendulum.cpp
  mujoco/model.cpp
  mujoco/locomotion.cpp
  mujoco/locomotion_env.cpp
  mujoco/offscreen.cpp
)
target_include_directories(kerb_env PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<BUILD_INTERFACE:${KERB_GENERATED_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/kerb>)
target_link_libraries(kerb_env
  PUBLIC kerb_util box2d::box2d opencv_core Threads::Threads OpenMP::OpenMP_CXX mujoco::mujoco
  PRIVATE kerb_flags opencv_imgproc opencv_imgcodecs opencv_videoio GIF::GIF nlohmann_json::nlohmann_json OSMesa::OSMesa)
# Where the data files live (env/core/data_dir.h): the source tree, for build-tree binaries, and the
# install prefix's share/kerb, for installed ones.
target_compile_definitions(kerb_env PRIVATE KERB_SOURCE_ROOT="${PROJECT_SOURCE_DIR}"
  KERB_INSTALL_DATA_ROOT="${CMAKE_INSTALL_FULL_DATADIR}/kerb")
# numpy does not fuse multiply-add; neither may we, or tracks and reset noise stop matching Gymnasium's.
set_source_files_properties(core/numpy_rng.cpp carracing/track.cpp mujoco/locomotion.cpp
  PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
# GCC 12's -O3 makes the rasteriser's row loops slower: frames 3% faster at -O2, pixel for pixel the
# same (A/B over 3,000 recorded frames, 2026-12-16). Placed last, this -O2 overrides the -O3 of a
# Release build.
set_source_files_properties(carracing/raster.cpp PROPERTIES COMPILE_OPTIONS "$<$<CONFIG:Release>:-O2>")

add_executable(carracing tools/carracing.cpp)
target_link_libraries(carracing PRIVATE kerb_env kerb_flags CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json
  opencv_imgcodecs opencv_imgproc opencv_highgui)

# `locomotion record --checkpoint` drives the robot with a trained policy, so this command (not kerb_env)
# links the PPO library.
add_executable(locomotion tools/locomotion.cpp)
target_link_libraries(locomotion PRIVATE kerb_env kerb_ppo kerb_flags CLI11::CLI11 fmt::fmt)
