# Dohare, Lan & Mahmood's policy-collapse experiment on Ant-v4: their PPO (ppo/recipes/dohare.yaml)
# with standard Adam, with non-stationary Adam (beta1 = beta2 = 0.99), and with non-stationary Adam
# plus coupled L2 1e-3 (their std.yml, ns.yml and l2.yml), 20M agent steps per run.
# Run: study run collapse_ant   (about 2 hours per run per core: 15 runs take ~30 core-hours;
# rerun the same command to continue, runs resume from their checkpoints)
name: collapse_ant
out: results/collapse_ant
description: >-
  PPO as Dohare et al. ran it on Ant (separate 256x256 ReLU actor and critic, LeCun init, one env,
  2048-step rollouts, 10 epochs of 16 minibatches, lr 1e-4 constant, no clipping of gradients,
  no observation or reward normalisation, advantages normalised over each rollout), with only the
  optimizer's settings changed. Scores are deterministic-policy returns over 10 held-out reset
  seeds every 200K steps; Dohare's own measure, the training episodes' returns binned per 250K
  steps, is plotted beside them.
base:
  recipe: dohare
  env: ant
configs:
  - {name: adam_0.9_0.999, beta1: 0.9, beta2: 0.999}
  - {name: ns_adam_0.99_0.99, beta1: 0.99, beta2: 0.99}
  - {name: ns_adam_l2_1e-3, beta1: 0.99, beta2: 0.99, weight_decay: 1e-3}
seeds: 5
budget: 20000000
eval: {every: 200000, episodes: 10}
workers: 2
threads: 1
# A run has learnt once its smoothed score (mean of 5 evaluations, 1M steps) passed 1000, and has
# collapsed if its last 1M steps average more than 30% of its peak below the peak.
collapse: {smooth: 5, final_window: 5, threshold: 1000, delta: 0.3, floor: 0}
bootstrap: {reps: 20000, confidence: 0.95, seed: 0}
baseline: adam_0.9_0.999
train_bin: 250000
