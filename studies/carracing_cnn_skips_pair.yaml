# The second trial of the aided pair: fresh seeds 21 and 22 of carracing_cnn_skips's config (the
# full-CNN recipe with skip_penalty: 5), trained side by side on the two cores (~65 min).
# Written after carracing_cnn_skips was scored (seeds 18-20 alone 893.0, 865.5, 829.7 on the 100
# held-out tracks; the pair 18 + 19 901.8 +- 19.2 and the triple 903.3 +- 21.1 passed, the pairs
# 19 + 20 899.3 +- 20.8 passed and 18 + 20 881.1 +- 90.4 failed) and before these two were trained.
# Decided before the runs are scored (100 held-out tracks 2e9.., deterministic, true reward, mean
# rule): the pair 21 + 22 as one is the aided pair recipe's second fresh trial and passes at >= 880
# with std <= 60; each run alone and the pair on the tracks 3e9.. are reported beside it.
# Scored: the pair 888.3 +- 74.3 (IQM 904.0) fails on its std (one track lost, 231.2); alone 876.3
# +- 76.2 and 856.9 +- 74.1. The runs took 59.9 min, side by side.
# Run: study run carracing_cnn_skips_pair (two runs at once, one thread each), then ppo-eval.
name: carracing_cnn_skips_pair
out: results/carracing_cnn_skips_pair
description: >-
  PPO on CarRacing-v3 (continuous, pixels) on the main job's defaults (gamma 0.995, 8 envs x 128
  steps, lr 2.5e-4 annealed to 0 over 2M agent steps, log std annealed from -0.5 to -2) with a
  tanh-squashed Gaussian, the full Nature CNN (32-64-64 channels, FC 512) and the skip aid at
  k = 5, seeds 21 and 22, trained side by side to drive as one. Scores are deterministic-policy
  returns, true reward, on 10 held-out tracks every 100K steps.
base:
  env: carracing
  continuous: true
configs:
  - {name: cnn1_skip5, distribution: tanh_gaussian, cnn_width: 1, hidden: 512, skip_penalty: 5}
seeds: [21, 22]
budget: 2000000
eval: {every: 100000, episodes: 10}
workers: 2
threads: 1
collapse: {smooth: 3, final_window: 4, threshold: 300, delta: 0.3, floor: 0}
bootstrap: {reps: 20000, confidence: 0.95, seed: 0}
