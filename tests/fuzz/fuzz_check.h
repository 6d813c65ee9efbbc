#pragma once
// What every fuzz target asserts beyond "no crash": a property that must hold, checked in every
// build type (assert() would vanish under NDEBUG).
#include <cstdio>
#include <cstdlib>

#define FUZZ_REQUIRE(cond, what)                                                        \
  do {                                                                                  \
    if (!(cond)) {                                                                      \
      std::fprintf(stderr, "fuzz property violated: %s (%s:%d)\n", what, __FILE__, __LINE__); \
      std::abort();                                                                     \
    }                                                                                   \
  } while (0)
