#pragma once
// Eigen for Kerb's networks. GCC 12 reports -Wmaybe-uninitialized inside its own AVX-512 intrinsic
// headers for Eigen's packet code (~1,500 false positives in a -march=native build; the variable
// is a "don't care" operand of a masked intrinsic). The warning is silenced for the text of these
// headers only, so Kerb's own code keeps it.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <Eigen/Core>
#include <Eigen/Eigenvalues>  // feature ranks (ppo/plasticity.h)
#include <Eigen/QR>           // orthogonal init
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
