# The adam_betas question with statistical power where runs are cheap: PPO on Pendulum-v1, the four
# beta pairs of adam_betas_quick, constant learning rate, 50 seeds per pair, 2M agent steps each.
# With 50 runs a collapse rate's 95% Wilson interval is [0.11, 0.33] at 10/50 and [0, 0.07] at 0/50,
# so 20% and 0% are told apart. About 70 minutes on 2 cores.
# Run: study run adam_betas_powered
name: adam_betas_powered
description: >-
  PPO on Pendulum-v1 (Kerb's Pendulum defaults, constant learning rate 1e-3); only Adam's
  (beta1, beta2) change. Scores are deterministic-policy returns over 10 held-out episodes every
  50K steps.
base:
  env: pendulum
  optimizer: adam_ppo
  lr_schedule: constant
configs:
  - {name: adam_0.9_0.999, beta1: 0.9, beta2: 0.999}
  - {name: ns_adam_0.99_0.99, beta1: 0.99, beta2: 0.99}
  - {name: adam_0.9_0.9, beta1: 0.9, beta2: 0.9}
  - {name: adam_0.99_0.999, beta1: 0.99, beta2: 0.999}
seeds: 50
budget: 2000000
eval: {every: 50000, episodes: 10}
workers: 2
threads: 1
# The quick study's rule: a random Pendulum policy scores about -1200 to -1500 (floor -1400);
# learned ones -150 to -200. Collapsed: the last 3 evaluations average more than 30% of
# (peak - floor) below the peak.
collapse: {smooth: 3, final_window: 3, threshold: -400, delta: 0.3, floor: -1400}
bootstrap: {reps: 20000, confidence: 0.95, seed: 0}
baseline: adam_0.9_0.999
train_bin: 50000
