#pragma once
// Gymnasium's NormalizeObservation followed by a clip (CleanRL's TransformObservation): a running
// mean and variance per feature (Chan's parallel update, count starting at 1e-4, variance at 1),
// and (x - mean) / sqrt(var + 1e-8) clipped to +-clip. The learner updates it with every new
// observation; evaluation applies it frozen. Saved with the model weights, since a policy trained
// on normalised inputs means nothing without it.
#include <cstddef>
#include <iosfwd>
#include <vector>

namespace kerb::ppo {

class ObsNormalizer {
 public:
  ObsNormalizer(std::size_t dim, double clip);
  std::size_t dim() const { return mean_.size(); }
  void update(const float* obs);                     // one observation
  void normalize(const float* in, float* out) const;  // frozen: no update
  const std::vector<double>& mean() const { return mean_; }
  const std::vector<double>& var() const { return var_; }
  double count() const { return count_; }

  void save(std::ostream& out) const;
  // Throws std::runtime_error on a truncated or corrupted section, or one of another size.
  void load(std::istream& in);

 private:
  std::vector<double> mean_, var_;
  double count_ = 1e-4;
  double clip_;
};

}  // namespace kerb::ppo
