# The skip aid on the full-CNN recipe. Over the 17 full-CNN runs scored alone on the 100 held-out
# tracks (seeds 1-17 of carracing_cnn, _triple, _pool, _value, _draws), a run's IQM follows the
# tiles it skips: the runs whose median episode skips 3-5 tiles have IQMs 880-889, those skipping
# 14-17 858-862. A skipped tile costs the true reward its own 1000/N and, with Gymnasium's lap rule,
# the lap, paid for only in the frames driven hundreds of steps later. The aid (skip_penalty: k,
# env/carracing/tile_skips.h) charges the learner k more tile rewards at the step a tile is
# skipped. At k = 2 on the half-width network (carracing_skips) it cut skips without finishing
# more laps; here k = 5, on the full CNN, three fresh seeds at once (~96 min).
# Decided before the runs are scored (100 held-out tracks 2e9.., deterministic, true reward):
# - The 17 runs without the aid: mean of their means 849.0 (sd 24.1 over runs, so a mean of three
#   such runs has SE 13.9), median IQM 875.4, median over runs of their episodes' median skipped
#   tiles 8.0. The aid joins the recipe if the three runs' mean of means exceeds 849.0 + 13.9 = 862.9
#   and at least two of the three have a median skipped-tiles count below 8.0; otherwise it is not
#   adopted, and the skips and laps are reported either way.
# - The pair 18 + 19 as one (mean rule) is the aided pair's first trial, the triple 18 + 19 + 20 its
#   first triple trial; each passes at >= 880 with std <= 60.
# Scored: alone 893.0 +- 27.5, 865.5 +- 107.0, 829.7 +- 136.2 (IQM 902.2, 900.2, 881.7; every run's
# median episode skips no tile): the mean of means 862.7 misses the rule's 862.9, so by the rule the
# aid alone is not adopted; the pair 18 + 19 901.8 +- 19.2 and the triple 903.3 +- 21.1 pass. The
# runs took 89.8-90.4 min, three at once.
# Run: study run carracing_cnn_skips (three runs at once, one thread each), then each run's
#   model.bin and the ensembles with ppo-eval --episodes 100 (and --seed 1000000000 for validation).
name: carracing_cnn_skips
out: results/carracing_cnn_skips
description: >-
  PPO on CarRacing-v3 (continuous, pixels) on the main job's defaults (gamma 0.995, 8 envs x 128
  steps, lr 2.5e-4 annealed to 0 over 2M agent steps, log std annealed from -0.5 to -2) with a
  tanh-squashed Gaussian and the full Nature CNN (32-64-64 channels, FC 512), and the skip aid at
  k = 5 (the learner loses 6 tile rewards in all for a tile it skips), seeds 18-20. Scores are
  deterministic-policy returns, true reward, on 10 held-out tracks every 100K steps.
base:
  env: carracing
  continuous: true
configs:
  - {name: cnn1_skip5, distribution: tanh_gaussian, cnn_width: 1, hidden: 512, skip_penalty: 5}
seeds: [18, 19, 20]
budget: 2000000
eval: {every: 100000, episodes: 10}
workers: 3
threads: 1
collapse: {smooth: 3, final_window: 4, threshold: 300, delta: 0.3, floor: 0}
bootstrap: {reps: 20000, confidence: 0.95, seed: 0}
