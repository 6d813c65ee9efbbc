#include "ppo/nn/sequential.h"

#include <stdexcept>

namespace kerb::nn {

template <class T>
Sequential<T>& Sequential<T>::add(std::unique_ptr<Layer<T>> l) {
  if (finalized_) throw std::logic_error("Sequential: cannot add layers after finalize()");
  shape_ = l->output_shape();
  layers_.push_back(std::move(l));
  return *this;
}

template <class T>
Sequential<T>& Sequential<T>::conv2d(int out_channels, int kernel, int stride, ConvAlgorithm algo) {
  return add(make_conv2d<T>(shape_, out_channels, kernel, stride, algo));
}
template <class T>
Sequential<T>& Sequential<T>::linear(int out) {
  return add(make_linear<T>(shape_, out));
}
template <class T>
Sequential<T>& Sequential<T>::activation(const std::string& kind) {
  return add(make_activation<T>(shape_, kind));
}

template <class T>
void Sequential<T>::finalize() {
  std::size_t n = 0;
  for (const auto& l : layers_) n += l->num_params();
  params_.assign(n, T(0));
  grads_.assign(n, T(0));
  p_ = params_.data();
  g_ = grads_.data();
  std::size_t off = 0;
  for (auto& l : layers_) {
    l->bind(p_ + off, g_ + off);
    off += l->num_params();
  }
  acts_.resize(layers_.size());
  deltas_.resize(layers_.size());
  // Blocked hand-offs: a layer that can give its output blocked, then only elementwise layers, then
  // one that can take it.
  std::vector<char> in_blocked(layers_.size(), 0), out_blocked(layers_.size(), 0);
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    if (!layers_[i]->can_block_output()) continue;
    std::size_t j = i + 1;
    while (j < layers_.size() && layers_[j]->elementwise()) ++j;
    if (j < layers_.size() && layers_[j]->can_block_input()) out_blocked[i] = in_blocked[j] = 1;
  }
  for (std::size_t i = 0; i < layers_.size(); ++i)
    if (in_blocked[i] || out_blocked[i]) layers_[i]->set_blocked(in_blocked[i], out_blocked[i]);
  finalized_ = true;
}

template <class T>
void Sequential<T>::bind_external(T* params, T* grads) {
  if (!finalized_) throw std::logic_error("Sequential: finalize() before bind_external()");
  std::copy(p_, p_ + params_.size(), params);
  std::copy(g_, g_ + params_.size(), grads);
  p_ = params, g_ = grads;
  std::size_t off = 0;
  for (auto& l : layers_) {
    l->bind(p_ + off, g_ + off);
    off += l->num_params();
  }
}

template <class T>
std::size_t Sequential<T>::param_offset(std::size_t i) const {
  std::size_t off = 0;
  for (std::size_t k = 0; k < i && k < layers_.size(); ++k) off += layers_[k]->num_params();
  return off;
}

template <class T>
void Sequential<T>::init(InitKind kind, double gain, double last_gain, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::size_t last = 0;
  for (std::size_t i = 0; i < layers_.size(); ++i)
    if (layers_[i]->num_params() > 0) last = i;
  for (std::size_t i = 0; i < layers_.size(); ++i) layers_[i]->init(kind, i == last ? last_gain : gain, rng);
}

template <class T>
const Mat<T>& Sequential<T>::forward(const Mat<T>& x) {
  if (!finalized_) throw std::logic_error("Sequential: call finalize() before forward()");
  if (x.cols() != input_.size())
    throw std::invalid_argument("Sequential: input has " + std::to_string(x.cols()) + " features, expected " +
                                std::to_string(input_.size()));
  if (!training_) {
    input_act_ = nullptr;
    const Mat<T>* in = &x;
    for (std::size_t i = 0; i < layers_.size(); ++i) {
      Mat<T>& out = scratch_[i % 2];
      out.resize(x.rows(), layers_[i]->output_shape().size());
      layers_[i]->forward(*in, out);
      in = &out;
    }
    return *in;
  }
  input_act_ = &x;
  const Mat<T>* in = &x;
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    acts_[i].resize(x.rows(), layers_[i]->output_shape().size());  // no-op when the size is unchanged
    layers_[i]->forward(*in, acts_[i]);
    in = &acts_[i];
  }
  return *in;
}

template <class T>
const Mat<T>& Sequential<T>::backward(const Mat<T>& dy, bool want_dx) {
  if (!training_) throw std::logic_error("Sequential: backward() in inference mode; call set_training(true)");
  if (!input_act_) throw std::logic_error("Sequential: backward() needs a forward() first");
  const Mat<T>* d = &dy;
  for (std::size_t i = layers_.size(); i-- > 0;) {
    const Mat<T>& x = i == 0 ? *input_act_ : acts_[i - 1];
    const bool need_dx = i > 0 || want_dx;
    if (need_dx) deltas_[i].resize(x.rows(), x.cols());
    layers_[i]->backward(x, acts_[i], *d, need_dx ? &deltas_[i] : nullptr);
    d = &deltas_[i];
  }
  return deltas_[0];
}

template <class T>
void Sequential<T>::zero_grad() {
  std::fill(g_, g_ + params_.size(), T(0));
}

template <class T>
bool Sequential<T>::has_kinks() const {
  for (const auto& l : layers_)
    if (l->has_kinks()) return true;
  return false;
}

template <class T>
std::string Sequential<T>::describe() const {
  std::string s;
  for (const auto& l : layers_) s += (s.empty() ? "" : " -> ") + l->name();
  return s + " (" + std::to_string(params_.size()) + " parameters)";
}

template <class T>
Sequential<T> nature_cnn(Shape input, int hidden, double width_scale, int out) {
  auto ch = [&](int c) { return std::max(1, static_cast<int>(c * width_scale + 0.5)); };
  Sequential<T> net(input);
  net.conv2d(ch(32), 8, 4).activation("relu").conv2d(ch(64), 4, 2).activation("relu").conv2d(ch(64), 3, 1)
      .activation("relu").linear(hidden).activation("relu");
  if (out > 0) net.linear(out);
  net.finalize();
  return net;
}

template <class T>
Sequential<T> mlp(int in, const std::vector<int>& hidden, int out, const std::string& act) {
  Sequential<T> net(Shape{in, 1, 1});
  for (int h : hidden) net.linear(h).activation(act);
  net.linear(out);
  net.finalize();
  return net;
}

template class Sequential<float>;
template class Sequential<double>;
template Sequential<float> nature_cnn<float>(Shape, int, double, int);
template Sequential<double> nature_cnn<double>(Shape, int, double, int);
template Sequential<float> mlp<float>(int, const std::vector<int>&, int, const std::string&);
template Sequential<double> mlp<double>(int, const std::vector<int>&, int, const std::string&);

}  // namespace kerb::nn
