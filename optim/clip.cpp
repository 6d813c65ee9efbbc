#include "optim/clip.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace kerb::optim {

double global_norm(std::span<const float> g) {
  double s = 0;
  for (float x : g) s += double(x) * x;
  return std::sqrt(s);
}

double clip_grad_norm(std::span<float> grads, double max_norm) {
  if (!(max_norm > 0))
    throw std::invalid_argument("max_grad_norm = " + std::to_string(max_norm) + " is out of range: it must be > 0");
  const double norm = global_norm(grads);
  if (!std::isfinite(norm)) return norm;
  const double coef = max_norm / (norm + 1e-6);
  if (coef < 1) {
    const float c = static_cast<float>(coef);
    for (float& x : grads) x *= c;
  }
  return norm;
}

}  // namespace kerb::optim
