#pragma once
// Plasticity diagnostics of a network (Dohare et al. 2024, loss-of-plasticity's lop/rl): what a
// network that stops learning looks like from inside. Every number has one definition, here.
//
//   dead_frac       the fraction of hidden units (the activations after each fully connected layer;
//                   a conv layer's feature maps are not counted) active on at
//                   most 1% of the inputs. A unit is active on an input where its activation's
//                   slope is at least 0.01: ReLU h > 0 (Dohare's rule), tanh |h| < 0.995 (a
//                   saturated tanh passes no gradient either), ELU and GELU h > 0.
//   approx_rank     of the last hidden layer's features (inputs x units): the fewest singular
//                   values whose sum reaches 99% of the sum of all (Dohare's plotted "stable_rank",
//                   the abs approximate rank); reported as a count of units.
//   effective_rank  exp(entropy of the singular values normalised to sum 1) (Roy & Vetterli 2007).
//   mean_abs_w      per linear or conv layer, in order: the mean |weight| (biases excluded).
// Singular values come from the eigenvalues of the features' Gram matrix in double precision.
#include <vector>

#include "ppo/nn/sequential.h"

namespace kerb::ppo {

struct RankSummary {
  double approx_rank = 0, effective_rank = 0;
};

using ConstMatRef = Eigen::Ref<const nn::Mat<float>>;

// Singular values of `features` (rows: inputs), largest first.
std::vector<double> singular_values(ConstMatRef features);
RankSummary rank_summary(const std::vector<double>& singular_values, double proportion = 0.99);

// The fraction of units active on at most `max_active` of the rows of `activations`, the outputs
// of an activation layer of kind `kind`.
struct UnitActivity {
  long units = 0, dead = 0;
};
UnitActivity unit_activity(ConstMatRef activations, const std::string& kind, double max_active = 0.01);

std::vector<double> mean_abs_weights(const nn::Sequential<float>& net);

struct PlasticityStats {
  double dead_frac = 0, approx_rank = 0, effective_rank = 0;
  std::vector<double> mean_abs_w;  // the trunk's layers, then the head's
};

// Runs `trunk` in training mode on `inputs` (its buffers are reused by the next forward) and
// measures its hidden units; `head` adds its weights to mean_abs_w.
PlasticityStats measure_plasticity(nn::Sequential<float>& trunk, const nn::Sequential<float>& head,
                                   const nn::Mat<float>& inputs);

// Whether the trunk's only hidden units are its output (a pixel trunk: conv maps, then one fully
// connected layer and its activation). Then the trunk's output on the inputs, as the policy
// computed it while acting, is all the measures need, and no second forward pass is run.
bool units_only_in_output(const nn::Sequential<float>& trunk);
// measure_plasticity's figures from `output`, the trunk's output on the inputs (units_only_in_output).
PlasticityStats measure_plasticity_of_output(const nn::Sequential<float>& trunk, const nn::Sequential<float>& head,
                                             ConstMatRef output);

}  // namespace kerb::ppo
