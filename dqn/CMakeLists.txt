# kerb_dqn: Double DQN with prioritized n-step replay over stacked frames, on kerb_nn's networks,
# optim/'s optimizers and env/'s CarRacing.
add_library(kerb_dqn config.cpp sum_tree.cpp replay.cpp q_network.cpp learner.cpp evaluate.cpp trainer.cpp)
target_include_directories(kerb_dqn PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/kerb>)
target_link_libraries(kerb_dqn PUBLIC kerb_nn kerb_optim kerb_env kerb_util PRIVATE kerb_flags fmt::fmt)

add_executable(dqn-train apps/dqn_train.cpp)
target_link_libraries(dqn-train PRIVATE kerb_dqn kerb_flags CLI11::CLI11 fmt::fmt)
add_executable(dqn-eval apps/dqn_eval.cpp)
target_link_libraries(dqn-eval PRIVATE kerb_dqn kerb_flags CLI11::CLI11)
