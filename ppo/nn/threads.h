#pragma once
// How many threads the networks compute with: Eigen's GEMMs and OpenMP's loops (oneDNN's
// convolutions and Kerb's own layers) both take the count from here.
namespace kerb::nn {

void set_compute_threads(int threads);

}  // namespace kerb::nn
