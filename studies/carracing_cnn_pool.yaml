# Two more runs of the full-CNN recipe (`ppo-train --continuous --config carracing_cnn`), fresh
# seeds 10 and 11, side by side on one core each (~65 min). The pair has passed in two trials of
# four (carracing_cnn: 1 + 2, 3 + 4 pass, 5 + 6 fails; carracing_cnn_triple: 7 + 8 fails).
# Decided before the runs are scored:
# - The pair 10 + 11, driving as one (ppo-eval --ensemble, deterministic actions averaged), is the
#   pair's fifth trial: it passes if it scores >= 880 with std <= 60 on the 100 held-out tracks
#   (2e9..); the tracks 3e9.. and the validation tracks (1e9..) are reported beside it.
# - With the runs of carracing_cnn_triple (seeds 7-9) and the pair's seeds 3 and 4, seven runs have
#   weights. Each run is scored alone on the validation tracks and the held-out tracks, to measure
#   how well a run's validation score picks the runs to pair: the two best of every three
#   consecutive-seed runs by validation (7-9, and 9-11), as one, are scored on the held-out tracks
#   (7-9's pick, 9 + 7, was scored before this file was written: 878.5 +- 68.0; 9-11's is fresh).
# Run: study run carracing_cnn_pool, then score as carracing_cnn_triple's README shows.
name: carracing_cnn_pool
out: results/carracing_cnn_pool
description: >-
  PPO on CarRacing-v3 (continuous, pixels) on the main job's defaults (gamma 0.995, 8 envs x 128
  steps, lr 2.5e-4 annealed to 0 over 2M agent steps, log std annealed from -0.5 to -2) with a
  tanh-squashed Gaussian and the full Nature CNN (32-64-64 channels, FC 512), seeds 10 and 11, two
  side by side to drive as one. Scores are deterministic-policy returns on 10 held-out tracks every
  100K steps.
base:
  env: carracing
  continuous: true
configs:
  - {name: cnn1, distribution: tanh_gaussian, cnn_width: 1, hidden: 512}
seeds: [10, 11]
budget: 2000000
eval: {every: 100000, episodes: 10}
workers: 2
threads: 1
collapse: {smooth: 3, final_window: 4, threshold: 300, delta: 0.3, floor: 0}
bootstrap: {reps: 20000, confidence: 0.95, seed: 0}
