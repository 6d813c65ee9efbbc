# The second trial of the aided triple: fresh seeds 23-25 of carracing_cnn_skips's config (the
# full-CNN recipe with skip_penalty: 5), trained three at once on the two cores (~90 min).
# Written after carracing_cnn_skips and carracing_cnn_skips_pair were scored (seeds 18-22 alone
# 893.0, 865.5, 829.7, 876.3, 856.9 on the 100 held-out tracks; the triple 18 + 19 + 20 903.3 +-
# 21.1 passed; of the aided pairs 18 + 19 and 19 + 20 passed, 18 + 20 and 21 + 22 failed on their
# std) and before these three were trained.
# Decided before the runs are scored (100 held-out tracks 2e9.., deterministic, true reward, mean
# rule): the triple 23 + 24 + 25 as one is the aided triple recipe's second fresh trial and passes
# at >= 880 with std <= 60; each run alone, the three pairs, and the triple on the tracks 3e9.. are
# reported beside it.
# Scored: the triple 900.0 +- 24.1 (IQM 906.5, no track under 750) passes; alone 879.3 +- 43.0,
# 848.7 +- 123.7, 849.0 +- 126.4; the pairs 23 + 24 893.4 +- 52.0, 23 + 25 883.5 +- 74.0, 24 + 25
# 892.6 +- 39.8; the triple on 3e9.. 892.3 +- 65.6. The runs took 98-99 min, three at once.
# Run: study run carracing_cnn_skips_triple (three runs at once, one thread each), then ppo-eval.
name: carracing_cnn_skips_triple
out: results/carracing_cnn_skips_triple
description: >-
  PPO on CarRacing-v3 (continuous, pixels) on the main job's defaults (gamma 0.995, 8 envs x 128
  steps, lr 2.5e-4 annealed to 0 over 2M agent steps, log std annealed from -0.5 to -2) with a
  tanh-squashed Gaussian, the full Nature CNN (32-64-64 channels, FC 512) and the skip aid at
  k = 5, seeds 23-25, trained three at once to drive as one. Scores are deterministic-policy
  returns, true reward, on 10 held-out tracks every 100K steps.
base:
  env: carracing
  continuous: true
configs:
  - {name: cnn1_skip5, distribution: tanh_gaussian, cnn_width: 1, hidden: 512, skip_penalty: 5}
seeds: [23, 24, 25]
budget: 2000000
eval: {every: 100000, episodes: 10}
workers: 3
threads: 1
collapse: {smooth: 3, final_window: 4, threshold: 300, delta: 0.3, floor: 0}
bootstrap: {reps: 20000, confidence: 0.95, seed: 0}
