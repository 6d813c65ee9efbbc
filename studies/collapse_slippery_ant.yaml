# Dohare et al.'s non-stationary Ant (SlipperyAnt in loss-of-plasticity): every 2M steps the floor
# friction changes, at the next episode end, to a new value drawn per seed log-uniformly from
# [0.02, 2]: regime k's friction is exp(u_k), u_k the k-th draw of numpy's
# default_rng(seed).uniform(ln 0.02, ln 2) (ppo/config.h). Same PPO and the same three optimizer
# settings as collapse_ant, 20M agent steps (10 regimes).
# Run: study run collapse_slippery_ant   (about 2 hours per run per core)
name: collapse_slippery_ant
out: results/collapse_slippery_ant
description: >-
  PPO as Dohare et al. ran it (ppo/recipes/dohare.yaml) on Ant whose floor friction changes every
  2M steps, with standard Adam, non-stationary Adam (0.99, 0.99), and non-stationary Adam with
  coupled L2 1e-3. Scores are deterministic-policy returns over 10 held-out reset seeds every 200K
  steps, on the friction the agent is training on at that moment; the training episodes' returns
  are binned per 100K steps as Dohare plots this task.
base:
  recipe: dohare
  env: ant
  friction_change_every: 2000000
  friction_low: 0.02
  friction_high: 2
configs:
  - {name: adam_0.9_0.999, beta1: 0.9, beta2: 0.999}
  - {name: ns_adam_0.99_0.99, beta1: 0.99, beta2: 0.99}
  - {name: ns_adam_l2_1e-3, beta1: 0.99, beta2: 0.99, weight_decay: 1e-3}
seeds: 5
budget: 20000000
eval: {every: 200000, episodes: 10}
workers: 2
threads: 1
collapse: {smooth: 5, final_window: 5, threshold: 1000, delta: 0.3, floor: 0}
bootstrap: {reps: 20000, confidence: 0.95, seed: 0}
baseline: adam_0.9_0.999
train_bin: 100000
