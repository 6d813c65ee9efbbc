# The adam_betas question on Pendulum-v1, where a run takes seconds: the same four beta pairs,
# constant learning rate, 1M agent steps. Finishes in about 8 minutes on 2 cores.
# Run: study run adam_betas_quick
name: adam_betas_quick
description: >-
  PPO on Pendulum-v1 (Kerb's Pendulum defaults, constant learning rate 1e-3); only Adam's
  (beta1, beta2) change. Scores are deterministic-policy returns over 10 held-out episodes.
base:
  env: pendulum
  optimizer: adam_ppo
  lr_schedule: constant
configs:
  - {name: adam_0.9_0.999, beta1: 0.9, beta2: 0.999}
  - {name: ns_adam_0.99_0.99, beta1: 0.99, beta2: 0.99}
  - {name: adam_0.9_0.9, beta1: 0.9, beta2: 0.9}
  - {name: adam_0.99_0.999, beta1: 0.99, beta2: 0.999}
seeds: 5
budget: 1000000
eval: {every: 50000, episodes: 10}
workers: 2
threads: 1
# A random Pendulum policy scores about -1200 to -1500 (floor -1400); learned ones -150 to -200.
collapse: {smooth: 3, final_window: 3, threshold: -400, delta: 0.3, floor: -1400}
bootstrap: {reps: 20000, confidence: 0.95, seed: 0}
baseline: adam_0.9_0.999
