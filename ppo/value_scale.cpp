#include "ppo/value_scale.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace kerb::ppo {

ValueScaleFit::ValueScaleFit(double gamma) : gamma_(gamma) {
  if (!(gamma > 0 && gamma < 1))
    throw std::invalid_argument("value scale: gamma " + std::to_string(gamma) + " must be in (0, 1)");
}

void ValueScaleFit::step(double value, double reward) {
  values_.push_back(value);
  rewards_.push_back(reward);
}

void ValueScaleFit::end_episode(bool terminated) {
  const long n = static_cast<long>(values_.size());
  // Terminated: every step's return runs to the end. Cut off: the last step only bootstraps the others.
  const long last = terminated ? n - 1 : n - 2;
  const double tail = terminated || n == 0 ? 0.0 : values_[n - 1];
  double ret = 0, discount_to_tail = 1;  // sum_{k=t}^{last} g^(k-t) r_k, and g^(last+1-t)
  for (long t = last; t >= 0; --t) {
    ret = rewards_[t] + gamma_ * ret;
    discount_to_tail *= gamma_;
    const double x = values_[t] - discount_to_tail * tail;
    sxy_ += x * ret;
    sxx_ += x * x;
    sum_values_ += values_[t];
    ++steps_;
  }
  values_.clear();
  rewards_.clear();
}

double ValueScaleFit::scale() const {
  if (steps_ == 0) throw std::runtime_error("value scale: no finished episode to fit it on");
  if (!(sxx_ > 0)) throw std::runtime_error("value scale: the values do not vary along the episodes; nothing to fit");
  return sxy_ / sxx_;
}

double ValueScaleFit::mean_scaled_value() const { return scale() * sum_values_ / static_cast<double>(steps_); }

}  // namespace kerb::ppo
