# The tanh-squashed Gaussian over twice the budget. On 2M steps it lost 3-6 of the 100 held-out
# tracks against the clipped Gaussian's 7-12, but its typical track (IQM 864-890) was no higher:
# the lap is still lost at a skipped tile or to the clock. The clipped Gaussian did not gain from
# 4M steps (it lost more tracks, carracing_4m and carracing_recipe); this asks whether the tanh
# policy, which loses fewer, does. The learning rate and the log std before the squash are annealed
# over the whole 4M steps.
# Run: study run carracing_tanh_4m (three runs side by side on two cores), then score each run's
# model.bin on the 100 held-out tracks with ppo-eval --episodes 100.
name: carracing_tanh_4m
out: results/carracing_tanh_4m
description: >-
  PPO on CarRacing-v3 (continuous, pixels) on the main job's defaults (gamma 0.995, half-width
  Nature CNN, 8 envs x 128 steps, lr 2.5e-4 annealed to 0, log std annealed from -0.5 to -2) with a
  tanh-squashed Gaussian, over 4M agent steps. Scores are deterministic-policy returns on 10
  held-out tracks every 200K steps.
base:
  env: carracing
  continuous: true
configs:
  - {name: tanh_4m, distribution: tanh_gaussian}
seeds: 3
budget: 4000000
eval: {every: 200000, episodes: 10}
workers: 3
threads: 1
collapse: {smooth: 3, final_window: 4, threshold: 300, delta: 0.3, floor: 0}
bootstrap: {reps: 20000, confidence: 0.95, seed: 0}
