# The Beta policy against the Gaussian on the main job: `ppo-train --continuous`'s defaults (2M
# steps, 8 envs, half-width Nature CNN, lr annealed), with only the continuous distribution changed.
# Petrazzini & Antonelo (2021) report Beta above Gaussian on CarRacing; xtma's Beta PPO is the best
# published PPO with the true reward (~860-865 re-scored). Run: study run carracing_beta (one run
# at a time on both cores, ~70 min per run on a 2-core Xeon VM, ~35 on the AMD EPYC VM), then score
# each run's model.bin on the 100 held-out tracks with ppo-eval --episodes 100.
name: carracing_beta
out: results/carracing_beta
description: >-
  PPO on CarRacing-v3 (continuous, pixels) with Kerb's defaults; the policy's distribution is the
  only change: a Gaussian clipped to the action box against a Beta on it (a = 1 + softplus,
  b = 1 + softplus, the mean as the deterministic action). Scores are deterministic-policy returns
  on 10 held-out tracks every 100K steps.
base:
  env: carracing
  continuous: true
  # the main job's defaults when these runs were made (before gamma 0.995 and the annealed log std)
  gamma: 0.99
  log_std_schedule: learned
  log_std_final: -1.6
configs:
  - {name: beta, distribution: beta}
  - {name: gaussian, distribution: gaussian}
seeds: 2
budget: 2000000
eval: {every: 100000, episodes: 10}
workers: 1
threads: 2
collapse: {smooth: 3, final_window: 4, threshold: 300, delta: 0.3, floor: 0}
bootstrap: {reps: 20000, confidence: 0.95, seed: 0}
baseline: gaussian
