# kerb_nn: layers and networks on Eigen with hand-written backward passes. PPO itself is issue 5.
add_library(kerb_nn nn/layers.cpp nn/sequential.cpp nn/weights.cpp)
target_include_directories(kerb_nn PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kerb_nn PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX kerb_optim PRIVATE kerb_flags)

add_executable(nn-bench nn/tools/nn_bench.cpp)
target_link_libraries(nn-bench PRIVATE kerb_nn kerb_optim kerb_flags CLI11::CLI11 fmt::fmt)
