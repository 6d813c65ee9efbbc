# kerb_studies: study files, the run harness, collapse metrics, seed statistics and reports.
add_library(kerb_studies metrics.cpp stats.cpp spec.cpp manifest.cpp runner.cpp slurm.cpp slurm_backend.cpp binned.cpp report.cpp tune.cpp evals.cpp)
target_include_directories(kerb_studies PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/kerb>)
target_link_libraries(kerb_studies PUBLIC kerb_ppo kerb_dqn PRIVATE kerb_flags yaml-cpp fmt::fmt nlohmann_json::nlohmann_json
  opencv_core NLopt::nlopt)

add_executable(study apps/study.cpp)
target_link_libraries(study PRIVATE kerb_studies kerb_flags CLI11::CLI11 fmt::fmt)
add_dependencies(study ppo-train)
