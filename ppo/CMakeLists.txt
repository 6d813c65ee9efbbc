# kerb_nn: layers and networks on Eigen with hand-written backward passes. PPO itself is issue 5.
add_library(kerb_nn nn/layers.cpp nn/sequential.cpp)
target_include_directories(kerb_nn PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kerb_nn PUBLIC Eigen3::Eigen PRIVATE kerb_flags)
