#pragma once
// The interface every Kerb optimizer has: it sees only a flat parameter buffer and a flat gradient
// buffer of the same length (fixed at construction), updates the parameters in place, and reports
// how large the step was. Nothing here knows about networks.
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <span>
#include <string>

namespace kerb::optim {

// Cheap to compute in the update loop itself; the study plots them to show *why* an optimizer made
// large steps (Dohare et al. 2023: default Adam jumps when small gradients are followed by a spike).
struct StepDiagnostics {
  double grad_norm = 0;             // L2 norm of the gradient given to step()
  double update_norm = 0;           // L2 norm of the parameter change
  double max_step_over_lr = 0;      // max_i |delta theta_i| / lr
  double frac_step_exceeds_lr = 0;  // fraction of coordinates with |delta theta_i| > lr
};

class Optimizer {
 public:
  explicit Optimizer(std::size_t n, double lr) : n_(n), lr_(lr) {}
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
  virtual void update(float* params, const float* grads, StepDiagnostics& d) = 0;
  // The buffers save_state writes, in order; each of length size().
  virtual std::span<const std::span<float>> state_buffers() = 0;
  // Integer state beyond the step count (e.g. Adam's bias-correction clock), saved with the buffers.
  virtual std::span<std::int64_t> state_counters() { return {}; }
  std::span<const std::span<float>> state_buffers_const() const {
    return const_cast<Optimizer*>(this)->state_buffers();
  }
  // Record one coordinate's change into the diagnostics.
  void account(double delta, StepDiagnostics& d) const {
    const double a = delta < 0 ? -delta : delta;
    d.update_norm += a * a;
    if (a > d.max_step_over_lr) d.max_step_over_lr = a;
    if (a > lr_) d.frac_step_exceeds_lr += 1;
  }

  std::size_t n_;
  double lr_;
  long t_ = 0;
};

}  // namespace kerb::optim
