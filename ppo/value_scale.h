#pragma once
// A critic's values in the true reward's units. Training divides rewards by a running std of the
// discounted return and does not save it, so each run's values are in units of its own; to compare
// two runs' values (ppo-eval --ensemble-rule value) each is scaled back first. The scale is fitted
// on episodes the run drives itself: the least-squares slope, through zero, of each step's realised
// discounted return on its value, where a time limit's cut-off tail is bootstrapped by the value of
// the episode's last observation:
//   terminated at T-1:  sigma * V_t                               = sum_{k=t}^{T-1} g^(k-t) r_k
//   truncated:          sigma * (V_t - g^(T-1-t) V_{T-1})         = sum_{k=t}^{T-2} g^(k-t) r_k
// (the critic's own target, unrolled to the episode's end).
#include <vector>

namespace kerb::ppo {

class ValueScaleFit {
 public:
  explicit ValueScaleFit(double gamma);  // the run's discount, in (0, 1)
  // The value of the observation acted on, and the reward of the step that followed.
  void step(double value, double reward);
  // After an episode's last step: terminated (no value after it) or cut off by a time limit.
  void end_episode(bool terminated);
  long steps() const { return steps_; }  // steps of finished episodes that entered the fit
  // True-reward units per unit of value; throws std::runtime_error before any step entered the fit
  // or when the values do not vary along the episodes (nothing to fit).
  double scale() const;
  // The mean value over the fitted steps, in true-reward units (scale() times the mean value): the
  // level the run's critic sits at on its own episodes.
  double mean_scaled_value() const;

 private:
  double gamma_;
  double sxy_ = 0, sxx_ = 0, sum_values_ = 0;
  long steps_ = 0;
  std::vector<double> values_, rewards_;  // the episode so far
};

}  // namespace kerb::ppo
