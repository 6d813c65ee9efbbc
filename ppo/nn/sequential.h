#pragma once
// A network: layers in order, with all their parameters in one contiguous buffer and all gradients
// in another. forward() keeps every activation (backward needs them); buffers are sized on the
// first call for a batch size and reused afterwards, so repeated calls allocate nothing.
// Flatten is implicit: a batch is already (batch, C*H*W), and Linear reads any input shape flat.
#include <array>
#include <memory>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "ppo/nn/layers.h"

namespace kerb::nn {

template <class T>
class Sequential {
 public:
  explicit Sequential(Shape input) : input_(input), shape_(input) {}

  Sequential& conv2d(int out_channels, int kernel, int stride, ConvAlgorithm algo = ConvAlgorithm::kAuto);
  Sequential& linear(int out);
  Sequential& activation(const std::string& kind);
  // Binds every layer to the flat buffers; call after the last layer is added.
  void finalize();
  // Moves the parameters into caller-owned buffers of num_params() values (a model made of several
  // networks keeps them all in one buffer for one optimizer). Current values are copied over.
  void bind_external(T* params, T* grads);
  std::size_t num_params() const { return params_.size(); }

  // Orthogonal with `gain` for every layer but the last, which gets `last_gain` (PPO: sqrt(2) for
  // the trunk, 0.01 for a policy head, 1 for a value head); or PyTorch's default init.
  void init(InitKind kind, double gain, double last_gain, std::uint64_t seed);

  const Mat<T>& forward(const Mat<T>& x);  // returns the output activation
  // Training mode (the default) keeps every activation for backward(); inference mode keeps none,
  // reusing two scratch buffers, and backward() is refused.
  void set_training(bool training) { training_ = training; }
  bool training() const { return training_; }
  // dL/d(output) -> accumulates into grads(); returns dL/d(input) when want_dx.
  const Mat<T>& backward(const Mat<T>& dy, bool want_dx = false);
  void zero_grad();

  std::span<T> params() { return {p_, params_.size()}; }
  std::span<T> grads() { return {g_, params_.size()}; }
  std::span<const T> params() const { return {p_, params_.size()}; }
  Shape input_shape() const { return input_; }
  Shape output_shape() const { return shape_; }
  std::size_t num_layers() const { return layers_.size(); }
  const Layer<T>& layer(std::size_t i) const { return *layers_[i]; }
  // Layer i's output from the last forward() in training mode (inference mode keeps none). Between
  // two oneDNN convolutions it is in oneDNN's blocked layout (Layer::set_blocked); the output of
  // the network and of every layer after a fully connected one is CHW.
  const Mat<T>& output(std::size_t i) const { return acts_.at(i); }
  // The parameter offset and count of layer i inside params().
  std::size_t param_offset(std::size_t i) const;
  bool has_kinks() const;
  std::string describe() const;

 private:
  Sequential& add(std::unique_ptr<Layer<T>> l);
  Shape input_, shape_;
  std::vector<std::unique_ptr<Layer<T>>> layers_;
  AlignedVector<T> params_, grads_;  // own storage (sizes the model even when bound externally)
  T* p_ = nullptr;
  T* g_ = nullptr;
  const Mat<T>* input_act_ = nullptr;
  std::vector<Mat<T>> acts_;   // acts_[i] = output of layer i
  std::vector<Mat<T>> deltas_;  // gradient w.r.t. each layer's input
  std::array<Mat<T>, 2> scratch_;  // inference ping-pong buffers
  bool finalized_ = false;
  bool training_ = true;
};

// The Nature DQN trunk: conv 32 8x8/4, 64 4x4/2, 64 3x3/1, linear `hidden`, ReLU throughout.
// width_scale multiplies the channel counts (0.5 smaller, 2 larger variants). out > 0 adds a linear
// output layer of that size (DQN's Q-values); 0 ends at the hidden features.
template <class T>
Sequential<T> nature_cnn(Shape input, int hidden = 512, double width_scale = 1.0, int out = 0);
// An MLP: linear+activation per hidden size, then a linear output layer.
template <class T>
Sequential<T> mlp(int in, const std::vector<int>& hidden, int out, const std::string& act = "tanh");

}  // namespace kerb::nn
