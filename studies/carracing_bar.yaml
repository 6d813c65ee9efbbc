# What the car's own gauges are worth. The report's preprocessing crops the frame's indicator bar
# (rows 84-95: true speed, the four wheels' ABS sensors, the steering angle, the gyroscope), so
# the policy must read its speed from the road's motion across four frames and cannot see a wheel
# lose grip or the body start to spin: the two ways the tanh runs lose their tracks (a spin at a
# hairpin, then the lap driven backwards; a corner overshot onto the grass) begin with a corner
# taken too fast. indicator_bar: true keeps the bar, the whole 96x96 frame area-resized to 84x84.
# Otherwise carracing_tanh's config (the main job's defaults with a tanh-squashed Gaussian).
# Decided before the runs are scored: the 24 tanh runs alone score 843.8 on average over the 100
# held-out tracks (std 31.9 across runs); four bar runs averaging >= 875.7 (two standard errors
# above) keep the bar, under 843.8 drop it, and between the two take four more seeds.
# Run: study run carracing_bar (two runs side by side on one core each), then score each run's
# model.bin on the 100 held-out tracks and the 100 validation tracks with ppo-eval --episodes 100.
name: carracing_bar
out: results/carracing_bar
description: >-
  PPO on CarRacing-v3 (continuous, pixels) on the main job's defaults (gamma 0.995, half-width
  Nature CNN, 8 envs x 128 steps, lr 2.5e-4 annealed to 0 over 2M agent steps, log std annealed
  from -0.5 to -2) with a tanh-squashed Gaussian, observing the frame's indicator bar (the whole
  frame resized to 84x84 instead of cropped). Scores are deterministic-policy returns on 10
  held-out tracks every 100K steps.
base:
  env: carracing
  continuous: true
configs:
  - {name: bar, distribution: tanh_gaussian, indicator_bar: true}
seeds: 4
budget: 2000000
eval: {every: 100000, episodes: 10}
workers: 2
threads: 1
collapse: {smooth: 3, final_window: 4, threshold: 300, delta: 0.3, floor: 0}
bootstrap: {reps: 20000, confidence: 0.95, seed: 0}
