# A fourth trial of "train eight, drive the best five on the validation tracks as one". On the tanh
# recipe (the main job's defaults with a tanh-squashed Gaussian, 2M agent steps) the three trials of
# carracing_tanh_ensemble scored 881.0 +- 44.5 (seeds 1-8, partly in-sample), 889.1 +- 27.7 (seeds
# 9-16) and 857.0 +- 52.2 (seeds 17-24) over the 100 held-out tracks: two passes of the bar (>= 880
# mean, <= 60 std) in three. Seeds 25-32 are a fresh pool of eight, trained as before (two side by
# side on one core each: ~100 min, inside the two hours).
# Decided before any run is scored: each run alone on the 100 validation tracks (1e9..), the five
# with the highest validation mean as one on the 100 held-out tracks (2e9..); the trial passes if
# they score >= 880 with std <= 60. Reported beside it, not deciding: the same ranking cut at every
# size k = 1..8 on the held-out tracks, and the k whose ensemble scores best on the validation tracks.
# Run: study run carracing_best5of8, then
#   scripts/ensemble-by-validation.sh 5 results/carracing_best5of8/best5of8_s25-32 \
#       results/carracing_best5of8/runs/tanh-s{25,26,27,28,29,30,31,32}
name: carracing_best5of8
out: results/carracing_best5of8
description: >-
  PPO on CarRacing-v3 (continuous, pixels) on the main job's defaults (gamma 0.995, half-width
  Nature CNN, 8 envs x 128 steps, lr 2.5e-4 annealed to 0 over 2M agent steps, log std annealed
  from -0.5 to -2) with a tanh-squashed Gaussian, seeds 25-32 (a fourth pool of eight).
  Scores are deterministic-policy returns on 10 held-out tracks every 100K steps.
base:
  env: carracing
  continuous: true
configs:
  - {name: tanh, distribution: tanh_gaussian}
seeds: [25, 26, 27, 28, 29, 30, 31, 32]
budget: 2000000
eval: {every: 100000, episodes: 10}
workers: 2
threads: 1
collapse: {smooth: 3, final_window: 4, threshold: 300, delta: 0.3, floor: 0}
bootstrap: {reps: 20000, confidence: 0.95, seed: 0}
