# A longer horizon against cut corners. Nine in ten of the tanh runs' evaluation episodes skip
# tiles (a bend cut across the grass or run wide), and a lap with a tile missed never finishes: it
# drives on to the 1000th frame at -0.1 a frame. Under gamma 0.995 per agent step, cutting a bend
# that saves a few steps brings every later tile a few steps sooner (~0.5% of their value per step)
# while the finished lap it forfeits pays only at the lap's end, discounted by 0.995^~190 = 0.39.
# Raising gamma from 0.99 to 0.995 was the largest single gain the main job has had
# (results/carracing_laps); this study goes further, to 0.998 and 0.999 (horizons of 500 and 1000
# agent steps, against episodes of 250). The tanh config otherwise (results/carracing_tanh).
# Run: study run carracing_gamma (two runs side by side on one core each), then score each run's
# model.bin on the 100 held-out tracks with ppo-eval --episodes 100.
name: carracing_gamma
out: results/carracing_gamma
description: >-
  PPO on CarRacing-v3 (continuous, pixels) on the main job's defaults (half-width Nature CNN,
  8 envs x 128 steps, lr 2.5e-4 annealed to 0 over 2M agent steps, log std annealed from -0.5 to
  -2) with a tanh-squashed Gaussian, and gamma 0.999 or 0.998 instead of 0.995 (GAE lambda 0.95).
  Scores are deterministic-policy returns on 10 held-out tracks every 100K steps.
base:
  env: carracing
  continuous: true
  distribution: tanh_gaussian
configs:
  - {name: gamma_0.999, gamma: 0.999}
  - {name: gamma_0.998, gamma: 0.998}
seeds: 2
budget: 2000000
eval: {every: 100000, episodes: 10}
workers: 2
threads: 1
collapse: {smooth: 3, final_window: 4, threshold: 300, delta: 0.3, floor: 0}
bootstrap: {reps: 20000, confidence: 0.95, seed: 0}
