#pragma once
// A convolution (no padding, float) computed by oneDNN's JIT kernels: the computation behind
// Conv2d's kOneDnn algorithm. Kerb's tensors stay what every layer sees (rows of samples in CHW
// order, weights (O, C, K, K), bias (O)); inside, oneDNN's blocked layouts are used where they are
// faster, reordered to and from Kerb's at each call. The primitives for a batch size are made on
// the first call with it and reused, so repeated calls allocate nothing.
//
// Threads: outside an OpenMP parallel region oneDNN splits the work over omp_get_max_threads();
// inside one (PPO's data-parallel halves) a call runs on its caller's thread. Results are
// deterministic for a given machine and thread count; they differ from Conv2d's own algorithms
// in summation order only.
#include <memory>

#include "ppo/nn/layers.h"

namespace kerb::nn {

// Whether this build has oneDNN (the Debian package libdnnl-dev; CMake option KERB_ONEDNN).
bool onednn_available();

// Whether OneDnnConv's backward pass for a convolution with fewer than 16 input channels runs as
// the equivalent stride-1 convolution over the input's space-to-depth form (C*s*s channels on the
// grid of s x s blocks), for which oneDNN has AVX-512 kernels: a stride that divides the kernel and
// 16, and C*s*s a multiple of 16 (conv1 of the Nature CNN: 4 frames, 8x8 / 4 -> 64 channels, 2x2 / 1).
bool onednn_space_to_depth_backward(Shape in, int kernel, int stride);

class OneDnnConv {
 public:
  // Throws std::runtime_error when the build has no oneDNN. src_blocked / dst_blocked: the input
  // (and its gradient) / the output (and its gradient) are in oneDNN's nChw16c layout (the channel
  // count a multiple of 16, so the size is CHW's) instead of CHW.
  OneDnnConv(Shape in, int out_channels, int kernel, int stride, bool src_blocked = false, bool dst_blocked = false);
  ~OneDnnConv();
  OneDnnConv(const OneDnnConv&) = delete;
  OneDnnConv& operator=(const OneDnnConv&) = delete;

  // y (n rows of O*Ho*Wo) = conv(x (n rows of C*H*W); w, b).
  void forward(const float* x, int n, const float* w, const float* b, float* y);
  // Adds dL/dw to gw and dL/db to gb; writes dL/dx when dx is not null. With fewer than 16 input
  // channels, see onednn_space_to_depth_backward.
  void backward(const float* x, const float* dy, int n, const float* w, float* gw, float* gb, float* dx);
  // n rows of an output-shaped tensor in this conv's output layout, written to chw in CHW.
  void output_to_chw(const float* y, int n, float* chw);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kerb::nn
