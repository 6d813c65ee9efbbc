#pragma once
// Subnormal floats in the learners' arithmetic. Near zero, IEEE arithmetic steps through subnormal
// numbers, which Intel cores compute through a microcode assist many times slower than a normal
// operation. Adam's moments of a parameter whose gradient is exactly zero (a dead unit's weights)
// decay through that range for thousands of steps: a DQN run on CarRacing slowed to ~60% of its
// speed as its units died (measured on a Xeon; AMD's cores take no such assist). The training and
// evaluation commands flush subnormals to zero (FTZ and DAZ, as TensorFlow's CPU kernels do); the
// simulators run with IEEE subnormals (env::VectorEnv and env::play_episodes scope them with
// IeeeSubnormals), so the envs stay bit-faithful to Gymnasium's.
namespace kerb::util {

// Flush-to-zero and denormals-are-zero on this thread and on OpenMP's workers (threads created
// later inherit the mode from the thread that creates them).
void flush_subnormals_in_all_threads();
bool subnormals_flushed();  // this thread's mode

// While alive, this thread computes with IEEE subnormals; the previous mode comes back after.
class IeeeSubnormals {
 public:
  IeeeSubnormals();
  ~IeeeSubnormals();
  IeeeSubnormals(const IeeeSubnormals&) = delete;
  IeeeSubnormals& operator=(const IeeeSubnormals&) = delete;

 private:
  unsigned int saved_ = 0;
};

}  // namespace kerb::util
