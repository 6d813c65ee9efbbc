#pragma once
// Global-norm gradient clipping over one flat gradient buffer (torch.nn.utils.clip_grad_norm_):
// scales the gradients by max_norm / (norm + 1e-6) when that is below 1.
#include <span>

namespace kerb::optim {

// Returns the norm before clipping. A non-finite norm leaves the gradients untouched and is
// returned as is, so the caller can stop the run with a clear message instead of stepping NaNs.
double clip_grad_norm(std::span<float> grads, double max_norm);
double global_norm(std::span<const float> grads);

}  // namespace kerb::optim
