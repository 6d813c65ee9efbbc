#include "ppo/nn/threads.h"

#include <omp.h>

#include <Eigen/Core>

namespace kerb::nn {

void set_compute_threads(int threads) {
  Eigen::setNbThreads(threads);
  omp_set_num_threads(threads);
}

}  // namespace kerb::nn
