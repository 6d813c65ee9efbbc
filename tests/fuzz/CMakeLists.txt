# libFuzzer targets (clang with -DKERB_FUZZ=ON; scripts/fuzz.sh builds and runs them). The
# libraries are built with -fsanitize=fuzzer-no-link,address,undefined (cmake/KerbWarnings.cmake),
# so coverage guides the fuzzer through Kerb's own parsers.
foreach(t config study track model checkpoint replay actions mujoco_model)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE kerb_studies kerb_ppo kerb_dqn kerb_env kerb_flags)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
endforeach()
