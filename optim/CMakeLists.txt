# kerb_optim: optimizers over flat float buffers. Depends on nothing but kerb_util (its state files).
add_library(kerb_optim optimizer.cpp adam.cpp sgd.cpp clip.cpp schedule.cpp)
target_include_directories(kerb_optim PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/kerb>)
target_link_libraries(kerb_optim PRIVATE kerb_util kerb_flags)
# errno from sqrt is never read here; without it the update loops, which take square roots, vectorise
# (the values are the same: IEEE square roots are correctly rounded either way).
target_compile_options(kerb_optim PRIVATE -fno-math-errno)
