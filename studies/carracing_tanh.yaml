# Steering without the bang-bang. Traced over 20 of the held-out tracks, the main job's policy
# steers at full lock on 60% of its steps: its Gaussian's mean sits beyond the action box, which the
# clip makes free, so the deterministic action is -1 or +1, and 24 of the 29 skips (cut or run-wide
# corners) come within 4 steps of full lock. A tanh-squashed Gaussian keeps the mean inside the box
# smoothly (the deterministic action is tanh of the mean). The main job's defaults otherwise,
# the log std of the Gaussian before the tanh annealed as the main job's is.
# Run: study run carracing_tanh (two runs side by side on one core each), then score each run's
# model.bin on the 100 held-out tracks with ppo-eval --episodes 100.
name: carracing_tanh
out: results/carracing_tanh
description: >-
  PPO on CarRacing-v3 (continuous, pixels) on the main job's defaults (gamma 0.995, half-width
  Nature CNN, 8 envs x 128 steps, lr 2.5e-4 annealed to 0 over 2M agent steps, log std annealed
  from -0.5 to -2) with a tanh-squashed Gaussian instead of the Gaussian clipped to the action box.
  Scores are deterministic-policy returns on 10 held-out tracks every 100K steps.
base:
  env: carracing
  continuous: true
configs:
  - {name: tanh, distribution: tanh_gaussian}
seeds: 4
budget: 2000000
eval: {every: 100000, episodes: 10}
workers: 2
threads: 1
collapse: {smooth: 3, final_window: 4, threshold: 300, delta: 0.3, floor: 0}
bootstrap: {reps: 20000, confidence: 0.95, seed: 0}
