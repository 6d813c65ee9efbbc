# Why the typical track misses its lap, and a training aid against it. Of the 2M runs' evaluation
# episodes that drive all 1000 frames, almost all have visited every tile but a few runs of 3-14
# consecutive ones: the car cut a corner across the grass, and with Gymnasium's lap rule (every
# tile, see shared/spec/carracing.md) the lap can then never end, so it scores ~870 instead of the
# ~915 of a finished lap. The true reward charges a skipped tile only its own 1000/N; the aid
# (skip_penalty: k) takes k more tile rewards from the learner for each tile the car passes
# without a wheel on it (env/carracing/tile_skips.h). Evaluation always scores the true reward.
# Run: study run carracing_skips (two runs side by side on one core each), then score each run's
# model.bin on the 100 held-out tracks with ppo-eval --episodes 100.
name: carracing_skips
out: results/carracing_skips
description: >-
  PPO on CarRacing-v3 (continuous, pixels) on the main job's defaults (gamma 0.995, the Gaussian's
  log std annealed to -2, half-width Nature CNN, 8 envs x 128 steps, lr 2.5e-4 annealed to 0 over
  2M agent steps), with the skip aid as the one change. Scores are deterministic-policy returns on
  10 held-out tracks every 100K steps.
base:
  env: carracing
  continuous: true
configs:
  - {name: default}
  - {name: skip_2, skip_penalty: 2}
seeds: 2
budget: 2000000
eval: {every: 100000, episodes: 10}
workers: 2
threads: 1
collapse: {smooth: 3, final_window: 4, threshold: 300, delta: 0.3, floor: 0}
bootstrap: {reps: 20000, confidence: 0.95, seed: 0}
baseline: default
