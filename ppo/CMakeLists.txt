# kerb_nn: layers and networks on Eigen with hand-written backward passes.
add_library(kerb_nn nn/layers.cpp nn/conv_onednn.cpp nn/sequential.cpp nn/threads.cpp nn/weights.cpp)
target_include_directories(kerb_nn PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/kerb>)
target_link_libraries(kerb_nn PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX kerb_util PRIVATE kerb_flags)
if(KERB_ONEDNN)
  target_link_libraries(kerb_nn PRIVATE DNNL::dnnl)
  target_compile_definitions(kerb_nn PRIVATE KERB_HAVE_ONEDNN)
endif()

add_executable(nn-bench nn/tools/nn_bench.cpp)
target_link_libraries(nn-bench PRIVATE kerb_nn kerb_optim kerb_flags CLI11::CLI11 fmt::fmt)

# kerb_ppo: the actor-critic, PPO's loss and GAE, the trainer and evaluation.
add_library(kerb_ppo config.cpp policy.cpp actor_critic.cpp obs_normalizer.cpp gae.cpp loss.cpp evaluate.cpp
  rollout.cpp update.cpp faults.cpp run_log.cpp checkpoint.cpp trainer.cpp plasticity.cpp value_scale.cpp)
target_include_directories(kerb_ppo PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/kerb>)
target_link_libraries(kerb_ppo PUBLIC kerb_nn kerb_optim kerb_env kerb_util Boost::headers PRIVATE kerb_flags yaml-cpp fmt::fmt)

add_executable(ppo-train apps/ppo_train.cpp)
target_link_libraries(ppo-train PRIVATE kerb_ppo kerb_flags CLI11::CLI11 fmt::fmt)
add_executable(ppo-eval apps/ppo_eval.cpp)
target_link_libraries(ppo-eval PRIVATE kerb_ppo kerb_flags CLI11::CLI11 nlohmann_json::nlohmann_json)
