# Three more runs of the full-CNN recipe (`ppo-train --continuous --config carracing_cnn`), fresh
# seeds 15-17, three at once on the two cores (~96 min), to measure what a user who trains a pair or
# a triple blind can expect. So far the pair passed three trials of six (1 + 2, 3 + 4, 12 + 13) and
# the triple one of two (12 + 13 + 14; 7 + 8 + 9 failed), and ensembles drawn from the same runs pass
# about two times in three.
# Decided before the runs are scored (an ensemble passes at >= 880 with std <= 60 on the 100 held-out
# tracks 2e9.., deterministic, mean rule):
# - The triple 15 + 16 + 17 is the triple recipe's third trial, the pair 15 + 16 the pair recipe's
#   seventh; each run alone is reported beside them, and the tracks 3e9.. for both ensembles.
# - The draws: every pair and every triple of the eight full-CNN runs with weights at hand (seeds 3,
#   4, 12-17: 28 pairs, 56 triples) on the held-out tracks. The share that passes and the mean of
#   their means estimate what one blind draw of the recipe scores; the draws share members, so they
#   are not independent trials and no CI is claimed from their count.
# Scored: the triple 823.3 +- 143.3 and the pair 15 + 16 872.4 +- 57.4 fail (the triple passes one
# trial of three, the pair three of seven); of the draws, 7 of 28 pairs and 13 of 56 triples pass,
# a pair 861.5 on average and a triple 867.3. The runs took 93.6-94.1 min, three at once.
# Run: study run carracing_cnn_draws (three runs at once, one thread each), then
#   scripts/carracing-draws.sh (every pair and triple of the runs it is given).
name: carracing_cnn_draws
out: results/carracing_cnn_draws
description: >-
  PPO on CarRacing-v3 (continuous, pixels) on the main job's defaults (gamma 0.995, 8 envs x 128
  steps, lr 2.5e-4 annealed to 0 over 2M agent steps, log std annealed from -0.5 to -2) with a
  tanh-squashed Gaussian and the full Nature CNN (32-64-64 channels, FC 512), seeds 15-17, trained
  three at once to drive as one. Scores are deterministic-policy returns on 10 held-out tracks
  every 100K steps.
base:
  env: carracing
  continuous: true
configs:
  - {name: cnn1, distribution: tanh_gaussian, cnn_width: 1, hidden: 512}
seeds: [15, 16, 17]
budget: 2000000
eval: {every: 100000, episodes: 10}
workers: 3
threads: 1
collapse: {smooth: 3, final_window: 4, threshold: 300, delta: 0.3, floor: 0}
bootstrap: {reps: 20000, confidence: 0.95, seed: 0}
