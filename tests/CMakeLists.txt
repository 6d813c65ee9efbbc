include(GoogleTest)
set(KERB_VECTORS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data/gymnasium-vectors")

add_executable(kerb_env_tests
  unit/env/vectors.cpp
  unit/env/test_numpy_rng.cpp
  unit/env/test_track.cpp
  unit/env/test_car_racing.cpp
  unit/env/test_raster.cpp
  unit/env/test_render.cpp
  unit/env/test_cli.cpp
  unit/env/test_wrappers.cpp
  unit/env/test_tile_skips.cpp
  unit/env/test_pendulum.cpp
  unit/env/test_vector_env.cpp
  unit/env/test_subnormals.cpp
  unit/env/test_video.cpp
  unit/env/test_episodes.cpp
  unit/env/test_episode_trace.cpp
)
target_link_libraries(kerb_env_tests PRIVATE kerb_env kerb_flags GTest::gtest_main nlohmann_json::nlohmann_json GIF::GIF
  opencv_imgcodecs opencv_imgproc opencv_videoio)
target_compile_definitions(kerb_env_tests PRIVATE KERB_VECTORS_DIR="${KERB_VECTORS_DIR}"
  KERB_CARRACING_BIN="$<TARGET_FILE:carracing>")
add_dependencies(kerb_env_tests carracing)
gtest_discover_tests(kerb_env_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(kerb_optim_tests
  unit/optim/test_adam.cpp
  unit/optim/test_sgd_clip_schedule.cpp
)
target_link_libraries(kerb_optim_tests PRIVATE kerb_optim kerb_flags GTest::gtest_main)
gtest_discover_tests(kerb_optim_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(kerb_util_tests unit/util/test_binary_io.cpp unit/util/test_csv_table.cpp unit/util/test_run_files.cpp)
target_link_libraries(kerb_util_tests PRIVATE kerb_util kerb_flags GTest::gtest_main nlohmann_json::nlohmann_json)
gtest_discover_tests(kerb_util_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(kerb_nn_tests unit/nn/test_layers.cpp unit/nn/test_weights.cpp)
target_link_libraries(kerb_nn_tests PRIVATE kerb_nn kerb_flags GTest::gtest_main)
if(KERB_ONEDNN)  # the oneDNN convolution tests exist only in a build that has it
  target_compile_definitions(kerb_nn_tests PRIVATE KERB_HAVE_ONEDNN)
endif()
gtest_discover_tests(kerb_nn_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(kerb_ppo_tests
  unit/ppo/test_gae_distributions.cpp
  unit/ppo/test_loss.cpp
  unit/ppo/test_config.cpp
  unit/ppo/test_training.cpp
  unit/ppo/test_ensemble.cpp
  unit/ppo/test_value_scale.cpp
  unit/ppo/test_make_env.cpp
  unit/ppo/test_obs_normalizer.cpp
  unit/ppo/test_plasticity.cpp
  unit/ppo/test_actor_critic.cpp
  unit/ppo/test_rollout.cpp
)
target_link_libraries(kerb_ppo_tests PRIVATE kerb_ppo kerb_flags GTest::gtest_main)
gtest_discover_tests(kerb_ppo_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(kerb_studies_tests
  unit/studies/test_metrics_stats.cpp
  unit/studies/test_spec.cpp
  unit/studies/test_runner.cpp
  unit/studies/test_tune.cpp
  unit/studies/test_binned.cpp
  unit/studies/test_evals.cpp
  unit/studies/test_slurm_submission.cpp
)
target_link_libraries(kerb_studies_tests PRIVATE kerb_studies kerb_flags GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(kerb_studies_tests PRIVATE KERB_PPO_TRAIN_BIN="$<TARGET_FILE:ppo-train>"
  KERB_DQN_TRAIN_BIN="$<TARGET_FILE:dqn-train>" KERB_STUDY_BIN="$<TARGET_FILE:study>")
add_dependencies(kerb_studies_tests ppo-train dqn-train study)
gtest_discover_tests(kerb_studies_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# Collapse regression tests: seeded Pendulum trainings judged by the study harness's detector.
add_executable(kerb_collapse_tests collapse/test_collapse.cpp)
target_link_libraries(kerb_collapse_tests PRIVATE kerb_studies kerb_flags GTest::gtest_main fmt::fmt)
execute_process(COMMAND ${CMAKE_CXX_COMPILER} -march=native -dM -E -x c++ /dev/null OUTPUT_VARIABLE KERB_MACROS)
set(KERB_ISA "")
foreach(isa AVX512F AVX2 FMA AVX SSE4_2)
  if(KERB_MACROS MATCHES "__${isa}__")
    string(APPEND KERB_ISA "${isa} ")
  endif()
endforeach()
set(KERB_BUILD_SIGNATURE "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} ${CMAKE_BUILD_TYPE} native=${KERB_NATIVE} ${KERB_ISA}sanitize=${KERB_SANITIZE}")
target_compile_definitions(kerb_collapse_tests PRIVATE KERB_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/golden"
  KERB_BUILD_SIGNATURE="${KERB_BUILD_SIGNATURE}")
gtest_discover_tests(kerb_collapse_tests PROPERTIES LABELS collapse DISCOVERY_TIMEOUT 60)

# The MuJoCo locomotion tasks against Gymnasium's own v4 output on this MuJoCo.
add_executable(kerb_mujoco_tests
  unit/mujoco/mujoco_vectors.cpp
  unit/mujoco/test_numpy_normal.cpp
  unit/mujoco/test_locomotion.cpp
  unit/mujoco/test_locomotion_cli.cpp
)
target_link_libraries(kerb_mujoco_tests PRIVATE kerb_env kerb_flags GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(kerb_mujoco_tests PRIVATE
  KERB_MUJOCO_VECTORS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/mujoco-vectors"
  KERB_FUZZ_REGRESSIONS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/fuzz"
  KERB_LOCOMOTION_BIN="$<TARGET_FILE:locomotion>")
add_dependencies(kerb_mujoco_tests locomotion)
gtest_discover_tests(kerb_mujoco_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The study harness's Slurm backend against a real one-node Slurm (scripts/slurm-local.sh start).
add_executable(kerb_slurm_tests slurm/test_slurm.cpp)
target_link_libraries(kerb_slurm_tests PRIVATE kerb_studies kerb_flags GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(kerb_slurm_tests PRIVATE KERB_PPO_TRAIN_BIN="$<TARGET_FILE:ppo-train>"
  KERB_STUDY_BIN="$<TARGET_FILE:study>")
add_dependencies(kerb_slurm_tests ppo-train study)
gtest_discover_tests(kerb_slurm_tests PROPERTIES LABELS slurm RUN_SERIAL TRUE DISCOVERY_TIMEOUT 60)

# The scripts that handle results: scripts/compact-study.sh deletes weights only when asked.
add_test(NAME scripts.compact_study COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_compact_study.sh
  ${PROJECT_SOURCE_DIR}/scripts/compact-study.sh)
set_tests_properties(scripts.compact_study PROPERTIES LABELS unit)
# scripts/carracing-ensemble.sh's orchestration (start, resume, skip, stop on failure, score every
# member), with stand-ins for ppo-train and ppo-eval.
add_test(NAME scripts.carracing_ensemble COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_carracing_ensemble.sh
  ${PROJECT_SOURCE_DIR}/scripts)
set_tests_properties(scripts.carracing_ensemble PROPERTIES LABELS unit)
# scripts/carracing-draws.sh: every pair and triple scored once, resumed, summarised, refusals.
add_test(NAME scripts.carracing_draws COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_carracing_draws.sh
  ${PROJECT_SOURCE_DIR}/scripts)
set_tests_properties(scripts.carracing_draws PROPERTIES LABELS unit)

# cmake --install into a temporary prefix, then tests/consumer built with find_package(Kerb).
add_test(NAME install.consumer COMMAND ${PROJECT_SOURCE_DIR}/scripts/test-install.sh ${CMAKE_BINARY_DIR})
set_tests_properties(install.consumer PROPERTIES LABELS install)

add_executable(kerb_dqn_tests unit/dqn/test_sum_tree.cpp unit/dqn/test_replay.cpp unit/dqn/test_learner.cpp
  unit/dqn/test_training.cpp)
target_link_libraries(kerb_dqn_tests PRIVATE kerb_dqn kerb_flags GTest::gtest_main)
target_compile_definitions(kerb_dqn_tests PRIVATE KERB_DQN_TRAIN_BIN="$<TARGET_FILE:dqn-train>"
  KERB_DQN_EVAL_BIN="$<TARGET_FILE:dqn-eval>" KERB_FUZZ_REGRESSIONS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/fuzz")
add_dependencies(kerb_dqn_tests dqn-train dqn-eval)
gtest_discover_tests(kerb_dqn_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
