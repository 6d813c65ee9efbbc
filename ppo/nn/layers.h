#pragma once
// Layers over batched tensors: a batch is a row-major (batch, C*H*W) Eigen matrix, each row one
// sample in CHW order (NCHW overall). A layer owns no parameter memory: the network binds it to
// slices of one contiguous parameter buffer and one gradient buffer, so an optimizer is a flat loop.
// Layers are templated on the scalar so the gradient check can run the same code in double.
#include <cstddef>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "util/eigen.h"

namespace kerb::nn {

template <class T>
using Mat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Parameter buffers are allocated with Eigen's alignment, so each layer's weights sit at the same
// address alignment in every run: Eigen's vectorised reductions peel by alignment, and a different
// peel is a different summation order (results would then depend on the heap layout).
template <class T>
using AlignedVector = std::vector<T, Eigen::aligned_allocator<T>>;

struct Shape {
  int c = 1, h = 1, w = 1;
  int size() const { return c * h * w; }
  bool operator==(const Shape&) const = default;
};

// kOrthogonal: orthogonal rows scaled by the gain, zero bias (CleanRL's layer_init). kTorchDefault:
// PyTorch's U(+-1/sqrt(fan_in)) for weights and bias. kLecun: N(0, gain^2 / fan_in), zero bias.
enum class InitKind { kOrthogonal, kTorchDefault, kLecun };

template <class T>
class Layer {
 public:
  virtual ~Layer() = default;
  virtual std::string name() const = 0;
  virtual Shape output_shape() const = 0;
  virtual std::size_t num_params() const { return 0; }
  // The first num_weights() of the parameters are weights, the rest biases.
  virtual std::size_t num_weights() const { return 0; }
  // params/grads point at num_params() values inside the network's buffers.
  virtual void bind(T* params, T* grads) { (void)params, (void)grads; }
  virtual void init(InitKind kind, double gain, std::mt19937_64& rng) { (void)kind, (void)gain, (void)rng; }
  // y = f(x); y is resized by the caller to (batch, output_shape().size()).
  virtual void forward(const Mat<T>& x, Mat<T>& y) = 0;
  // Given x, y = f(x) and dL/dy: accumulates dL/dparams into the bound gradients and, when dx is
  // not null, writes dL/dx.
  virtual void backward(const Mat<T>& x, const Mat<T>& y, const Mat<T>& dy, Mat<T>* dx) = 0;
  // Whether dy/dx has kinks (ReLU): the gradient check skips coordinates that straddle one.
  virtual bool has_kinks() const { return false; }

  // oneDNN's channel-blocked layout (nChw16c) between two convolutions, agreed by
  // Sequential::finalize so that no reorder to CHW and back runs between them: a layer says whether
  // it can give its output or take its input (and give its input gradient) in that layer, and an
  // elementwise layer passes any layout through. Only Conv2d on oneDNN takes part.
  virtual bool elementwise() const { return false; }
  virtual bool can_block_output() const { return false; }
  virtual bool can_block_input() const { return false; }
  virtual void set_blocked(bool input, bool output) { (void)input, (void)output; }
};

template <class T>
std::unique_ptr<Layer<T>> make_linear(Shape in, int out);
// How a Conv2d computes. kIm2col: one GEMM over a patch matrix. kShifted (a stride that divides
// the kernel): space-to-depth, then one GEMM per kernel block read in place, no patch matrix, at the
// cost of computing (and discarding) a border. kOneDnn (float only, in a build with oneDNN):
// oneDNN's JIT kernels (ppo/nn/conv_onednn.h). kAuto: oneDNN for float where the build has it;
// otherwise shifted where that border is <= 25% of the work (conv1 and conv2 of the Nature CNN),
// else im2col. All give the same values up to summation order.
enum class ConvAlgorithm { kAuto, kIm2col, kShifted, kOneDnn };
// The one of Kerb's own algorithms (im2col or shifted) kAuto resolves to for this shape: always
// for double, and for float in a build without oneDNN.
ConvAlgorithm pick_conv_algorithm(Shape in, int kernel, int stride);

template <class T>
std::unique_ptr<Layer<T>> make_conv2d(Shape in, int out_channels, int kernel, int stride,
                                      ConvAlgorithm algo = ConvAlgorithm::kAuto);
// "relu", "tanh", "elu", "gelu" (tanh approximation); shape-preserving.
template <class T>
std::unique_ptr<Layer<T>> make_activation(Shape in, const std::string& kind);

}  // namespace kerb::nn
