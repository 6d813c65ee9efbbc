# Compile flags shared by every Kerb target, as one interface library.
add_library(kerb_flags INTERFACE)
target_compile_options(kerb_flags INTERFACE -Wall -Wextra -Wpedantic -Wno-unused-parameter)
target_compile_options(kerb_flags INTERFACE $<$<CONFIG:Release>:-O3>)
if(KERB_NATIVE)
  target_compile_options(kerb_flags INTERFACE -march=native)
endif()
if(KERB_SANITIZE)
  target_compile_options(kerb_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                              -fno-sanitize-recover=undefined)
  target_link_options(kerb_flags INTERFACE -fsanitize=address,undefined)
endif()
