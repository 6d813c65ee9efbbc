#pragma once
// Eigen's decompositions (QR for orthogonal init, the eigensolver for feature ranks), included with
// the -Wmaybe-uninitialized rule of ppo/nn/eigen.h.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include "ppo/nn/eigen.h"
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
