#pragma once
// The interface every Kerb optimizer has: it sees only a flat parameter buffer and a flat gradient
// buffer of the same length (fixed at construction), updates the parameters in place, and reports
// how large the step was. Nothing here knows about networks.
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <span>
#include <string>
#include <vector>

namespace kerb::optim {

// Measured by step() from the parameters before and after the update; the study plots them to show
// *why* an optimizer made large steps (Dohare et al. 2023: default Adam jumps when small gradients
// are followed by a spike).
struct StepDiagnostics {
  double grad_norm = 0;             // L2 norm of the gradient given to step()
  double update_norm = 0;           // L2 norm of the parameter change
  double max_step_over_lr = 0;      // max_i |delta theta_i| / lr
  double frac_step_exceeds_lr = 0;  // fraction of coordinates with |delta theta_i| > lr
};

class Optimizer {
 public:
  explicit Optimizer(std::size_t n, double lr) : n_(n), lr_(lr), before_(n) {}
  virtual ~Optimizer() = default;

  // Throws std::invalid_argument if the spans are not both of length size().
  StepDiagnostics step(std::span<float> params, std::span<const float> grads);

  virtual void reset_state() = 0;  // moments and step count back to their initial values
  virtual std::string name() const = 0;
  long steps() const { return t_; }

  double lr() const { return lr_; }
  void set_lr(double lr);  // schedules call this before each step
  std::size_t size() const { return n_; }

  // Binary state (header, kind, size, step count, buffers, checksum) so training resumes bit for bit.
  void save_state(std::ostream& out) const;
  // Throws std::runtime_error on a truncated, corrupted or mismatched (other kind or size) state.
  void load_state(std::istream& in);

 protected:
  // The update itself, coordinate by coordinate; step() measures the change it made.
  virtual void update(float* params, const float* grads) = 0;
  // The buffers save_state writes, in order; each of length size().
  virtual std::span<const std::span<float>> state_buffers() = 0;
  // Integer state beyond the step count (e.g. Adam's bias-correction clock), saved with the buffers.
  virtual std::span<std::int64_t> state_counters() { return {}; }
  std::span<const std::span<float>> state_buffers_const() const {
    return const_cast<Optimizer*>(this)->state_buffers();
  }
  std::size_t n_;
  double lr_;
  long t_ = 0;

 private:
  void measure_step(const float* params, StepDiagnostics& d) const;
  std::vector<float> before_;  // the parameters as step() found them
};

}  // namespace kerb::optim
