# The candidate recipe for the main job (studies/carracing_recipe.yaml) over twice its budget: gamma
# 0.995 and the Gaussian's log std annealed linearly from -0.5 to -2 (sigma 0.61 -> 0.14) instead of
# learned, over 8M agent steps with the learning rate annealed to 0 over the whole budget. One run
# at a time on two threads (~70 min per run on a 2-core AMD EPYC VM at ~1,900 agent steps/s), then
# score each run's model.bin on the 100 held-out tracks with ppo-eval --episodes 100.
name: carracing_recipe_8m
out: results/carracing_recipe_8m
description: >-
  PPO on CarRacing-v3 (continuous, pixels): Kerb's defaults (half-width Nature CNN, 8 envs x 128
  steps, lr 2.5e-4 annealed linearly to 0) with gamma 0.995 and a linearly annealed log std, over
  8M agent steps. Scores are deterministic-policy returns on 10 held-out tracks every 200K steps.
base:
  env: carracing
  continuous: true
configs:
  - {name: gamma_0.995_logstd_2_8m, gamma: 0.995, log_std_schedule: linear, log_std_final: -2.0}
seeds: 3
budget: 8000000
eval: {every: 200000, episodes: 10}
workers: 1
threads: 2
collapse: {smooth: 3, final_window: 4, threshold: 300, delta: 0.3, floor: 0}
bootstrap: {reps: 20000, confidence: 0.95, seed: 0}
