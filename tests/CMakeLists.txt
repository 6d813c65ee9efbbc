include(GoogleTest)
set(KERB_VECTORS_DIR "${PROJECT_SOURCE_DIR}/../shared/spec/gymnasium-vectors" CACHE PATH
    "Gymnasium reference vectors (shared/spec/gymnasium-vectors)")
if(NOT EXISTS "${KERB_VECTORS_DIR}/track_seed0.json")
  set(KERB_VECTORS_DIR "${PROJECT_SOURCE_DIR}/tests/data/gymnasium-vectors" CACHE PATH "" FORCE)
endif()

add_executable(kerb_env_tests
  unit/env/test_numpy_rng.cpp
  unit/env/test_track.cpp
  unit/env/test_car_racing.cpp
  unit/env/test_raster.cpp
  unit/env/test_render.cpp
)
target_link_libraries(kerb_env_tests PRIVATE kerb_env kerb_flags GTest::gtest_main nlohmann_json::nlohmann_json
  opencv_imgcodecs opencv_imgproc)
target_compile_definitions(kerb_env_tests PRIVATE KERB_VECTORS_DIR="${KERB_VECTORS_DIR}"
  KERB_CARRACING_BIN="$<TARGET_FILE:carracing>")
add_dependencies(kerb_env_tests carracing)
gtest_discover_tests(kerb_env_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
