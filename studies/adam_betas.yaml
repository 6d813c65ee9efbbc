# Does default Adam make PPO collapse on CarRacing, and does beta1 = beta2 = 0.99 prevent it?
# The project report saw its PPO become unstable after ~600K steps; Dohare, Lan & Mahmood (2023)
# blame Adam's beta1 < beta2 and propose equal betas. Four beta pairs, everything else Kerb's
# CarRacing continuous defaults, except a constant learning rate: annealing to zero (the default
# recipe) shrinks every step late in training and would hide exactly the effect under study.
# Run: study run adam_betas   (about 40 min a run per core; resumable, commit runs as they finish)
name: adam_betas
description: >-
  PPO on CarRacing-v3 (continuous, pixels), Kerb defaults with a constant learning rate 2.5e-4;
  only Adam's (beta1, beta2) change. Scores are deterministic-policy returns on 8 held-out tracks
  (the same 8 at every evaluation, disjoint from training tracks).
base:
  env: carracing
  continuous: true
  # the main job's defaults when these runs were made (before gamma 0.995 and the annealed log std)
  gamma: 0.99
  log_std_schedule: learned
  log_std_final: -1.6
  optimizer: adam_ppo
  lr_schedule: constant
configs:
  - {name: adam_0.9_0.999, beta1: 0.9, beta2: 0.999}   # torch.optim.Adam's defaults
  - {name: ns_adam_0.99_0.99, beta1: 0.99, beta2: 0.99}  # Dohare et al.'s non-stationary Adam
  - {name: adam_0.9_0.9, beta1: 0.9, beta2: 0.9}        # equal betas, short memory
  - {name: adam_0.99_0.999, beta1: 0.99, beta2: 0.999}  # slow first moment, unequal
seeds: 5
budget: 1000000
eval: {every: 50000, episodes: 8}
workers: 2   # two 1-thread runs side by side
threads: 1   # a 1-thread run made 430-570 agent steps/s here, a 2-thread run 450-470: two 1-thread runs do ~2x the work
# Collapse: the smoothed peak passed 300 and the mean of the last 4 evaluations lost more than 30%
# of it. CarRacing's "nothing learned" return is about -50 to 0, so floor 0.
collapse: {smooth: 3, final_window: 4, threshold: 300, delta: 0.3, floor: 0}
bootstrap: {reps: 20000, confidence: 0.95, seed: 0}
baseline: adam_0.9_0.999
