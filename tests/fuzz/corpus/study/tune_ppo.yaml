# Tune PPO's lr, Adam's betas, the clip range and the entropy bonus on Pendulum with NLopt's
# Subplex, collapse-aware: the objective is the final score minus half the drop from the peak.
# Every point trains the same 3 seeds; the best is re-evaluated on 5 fresh seeds against the base.
# Run: study tune tune_ppo   (about 10 minutes on one core); compare: study tune tune_ppo_random
name: tune_ppo
base: {env: pendulum, lr_schedule: constant, beta1: 0.9, beta2: 0.999}   # the search starts at default Adam
search:
  lr: {min: 1e-4, max: 1e-2, scale: log}
  beta1: {min: 0.5, max: 0.995, scale: log1m}
  beta2: {min: 0.9, max: 0.9999, scale: log1m}
  clip: {min: 0.05, max: 0.5}
  entropy_coef: {min: 0, max: 0.02}
algorithm: LN_SBPLX
max_evals: 30
objective: final_minus_drop
drop_weight: 0.5
failure_score: -2000
initial_step: 0.25
rng_seed: 0
seeds: [1, 2, 3]
fresh_seeds: [101, 102, 103, 104, 105]
budget: 200000
eval: {every: 20000, episodes: 5}
workers: 1
threads: 1
out: results/tune_ppo/sbplx
collapse: {smooth: 3, final_window: 3, threshold: -400, delta: 0.3, floor: -1400}
bootstrap: {reps: 10000}
