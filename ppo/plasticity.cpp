#include "ppo/plasticity.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

#include "util/eigen.h"

namespace kerb::ppo {

std::vector<double> singular_values(ConstMatRef features) {
  const Eigen::MatrixXd f = features.cast<double>();
  // The Gram matrix of the narrower side: its eigenvalues are the squared singular values.
  const Eigen::MatrixXd gram = f.cols() <= f.rows() ? Eigen::MatrixXd(f.transpose() * f) : Eigen::MatrixXd(f * f.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(gram, Eigen::EigenvaluesOnly);
  std::vector<double> sv(static_cast<std::size_t>(gram.rows()));
  for (Eigen::Index i = 0; i < gram.rows(); ++i) sv[static_cast<std::size_t>(i)] = std::sqrt(std::max(0.0, eig.eigenvalues()[i]));
  std::sort(sv.begin(), sv.end(), std::greater<>());
  return sv;
}

RankSummary rank_summary(const std::vector<double>& sv, double proportion) {
  RankSummary r;
  double total = 0;
  for (double s : sv) total += s;
  if (!(total > 0)) return r;
  double acc = 0, entropy = 0;
  for (std::size_t i = 0; i < sv.size(); ++i) {
    acc += sv[i];
    if (r.approx_rank == 0 && acc >= proportion * total) r.approx_rank = static_cast<double>(i + 1);
    const double p = sv[i] / total;
    if (p > 0) entropy -= p * std::log(p);
  }
  if (r.approx_rank == 0) r.approx_rank = static_cast<double>(sv.size());  // rounding left acc short
  r.effective_rank = std::exp(entropy);
  return r;
}

UnitActivity unit_activity(ConstMatRef a, const std::string& kind, double max_active) {
  UnitActivity u;
  u.units = a.cols();
  if (a.rows() == 0) return u;
  const bool tanh = kind == "tanh";
  for (Eigen::Index j = 0; j < a.cols(); ++j) {
    long active = 0;
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
      const float h = a(i, j);
      active += tanh ? std::abs(h) < 0.995f : h > 0.f;
    }
    if (static_cast<double>(active) <= max_active * static_cast<double>(a.rows())) ++u.dead;
  }
  return u;
}

std::vector<double> mean_abs_weights(const nn::Sequential<float>& net) {
  std::vector<double> out;
  const auto p = net.params();
  for (std::size_t i = 0; i < net.num_layers(); ++i) {
    const std::size_t nw = net.layer(i).num_weights();
    if (nw == 0) continue;
    const std::size_t off = net.param_offset(i);
    double s = 0;
    for (std::size_t k = 0; k < nw; ++k) s += std::abs(p[off + k]);
    out.push_back(s / static_cast<double>(nw));
  }
  return out;
}

namespace {

// The layers whose outputs are units: the activations after a fully connected layer (a conv
// layer's are feature maps).
std::vector<std::size_t> unit_layers(const nn::Sequential<float>& trunk) {
  std::vector<std::size_t> out;
  for (std::size_t i = 1; i < trunk.num_layers(); ++i)
    if (trunk.layer(i).num_params() == 0 && trunk.layer(i - 1).name().rfind("linear", 0) == 0) out.push_back(i);
  return out;
}

// The measures from each unit layer's outputs (in layer order; the last is the features).
PlasticityStats summarize(const nn::Sequential<float>& trunk, const nn::Sequential<float>& head,
                          const std::vector<std::size_t>& layers, const std::vector<ConstMatRef>& outputs) {
  PlasticityStats st;
  long units = 0, dead = 0;
  for (std::size_t j = 0; j < layers.size(); ++j) {
    const UnitActivity u = unit_activity(outputs[j], trunk.layer(layers[j]).name());
    units += u.units, dead += u.dead;
  }
  st.dead_frac = units > 0 ? static_cast<double>(dead) / static_cast<double>(units) : 0.0;
  if (!outputs.empty()) {
    const RankSummary r = rank_summary(singular_values(outputs.back()));
    st.approx_rank = r.approx_rank, st.effective_rank = r.effective_rank;
  }
  st.mean_abs_w = mean_abs_weights(trunk);
  for (double w : mean_abs_weights(head)) st.mean_abs_w.push_back(w);
  return st;
}

}  // namespace

PlasticityStats measure_plasticity(nn::Sequential<float>& trunk, const nn::Sequential<float>& head,
                                   const nn::Mat<float>& inputs) {
  const bool was_training = trunk.training();
  trunk.set_training(true);
  trunk.forward(inputs);
  const std::vector<std::size_t> layers = unit_layers(trunk);
  std::vector<ConstMatRef> outputs;
  for (std::size_t i : layers) outputs.emplace_back(trunk.output(i));
  PlasticityStats st = summarize(trunk, head, layers, outputs);
  trunk.set_training(was_training);
  return st;
}

bool units_only_in_output(const nn::Sequential<float>& trunk) {
  const std::vector<std::size_t> layers = unit_layers(trunk);
  return layers.size() == 1 && layers[0] + 1 == trunk.num_layers();
}

PlasticityStats measure_plasticity_of_output(const nn::Sequential<float>& trunk, const nn::Sequential<float>& head,
                                             ConstMatRef output) {
  if (!units_only_in_output(trunk))
    throw std::logic_error("measure_plasticity_of_output: the trunk has hidden units before its output");
  return summarize(trunk, head, unit_layers(trunk), {output});
}

}  // namespace kerb::ppo
