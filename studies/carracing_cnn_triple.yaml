# Three runs of the full Nature CNN driving as one. Two of them (carracing_cnn's pair) passed the
# bar in two of three trials: the pairs 1 + 2 (892.3, read after the fact), 3 + 4 (890.3 +- 20.8)
# and 5 + 6 (865.3 +- 53.5) on the 100 held-out tracks. A pair fails where both runs lose the same
# track or where one run is weak (seeds 5 and 6 alone: 856.2 and 839.7); a third vote outweighs a
# single run's spin. Three runs side by side on the two cores take ~100 min, inside the two hours.
# The runs are carracing_cnn's (the recipe carracing_cnn: the main job's defaults, a tanh-squashed
# Gaussian, the full CNN), on fresh seeds 7-9.
# Decided before the runs are scored:
# - The triple 7 + 8 + 9, driving as one (ppo-eval --ensemble, deterministic actions averaged),
#   passes if it scores >= 880 with std <= 60 on the 100 held-out tracks (2e9..).
# - The pair 7 + 8 is the pair's fourth trial, by the same rule.
# - Every triple and every pair of the five kept runs (carracing_cnn's seeds 3 and 4, and 7-9) is
#   scored on the same tracks, to see how often a k-run ensemble passes: ten triples, ten pairs.
#   Those share runs, so they are a spread, not ten trials.
# - Three runs as one becomes the recipe if the fresh triple passes and at least eight of the ten
#   triples pass; the 3e9.. and the validation tracks (1e9..) are reported beside it.
# Scored: the triple 7 + 8 + 9 870.9 +- 98.7 (one track at 229.2): fails; below its best member
# (seed 9 alone 881.3 +- 49.9), since seeds 7 and 8 are weak runs (834.2, 855.3). The pair 7 + 8
# 862.1 +- 90.7: fails. Six of the ten triples pass, two of the ten pairs: three as one is not the
# recipe. The runs took 87.4-89.3 min, three at once on the two cores.
# Run: study run carracing_cnn_triple (three runs at once, one thread each), then score with
# ppo-eval --checkpoint A/model.bin --ensemble B/model.bin --ensemble C/model.bin --episodes 100.
name: carracing_cnn_triple
out: results/carracing_cnn_triple
description: >-
  PPO on CarRacing-v3 (continuous, pixels) on the main job's defaults (gamma 0.995, 8 envs x 128
  steps, lr 2.5e-4 annealed to 0 over 2M agent steps, log std annealed from -0.5 to -2) with a
  tanh-squashed Gaussian and the full Nature CNN (32-64-64 channels, FC 512), seeds 7-9, trained
  three at once to drive as one. Scores are deterministic-policy returns on 10 held-out tracks
  every 100K steps.
base:
  env: carracing
  continuous: true
configs:
  - {name: cnn1, distribution: tanh_gaussian, cnn_width: 1, hidden: 512}
seeds: [7, 8, 9]
budget: 2000000
eval: {every: 100000, episodes: 10}
workers: 3
threads: 1
collapse: {smooth: 3, final_window: 4, threshold: 300, delta: 0.3, floor: 0}
bootstrap: {reps: 20000, confidence: 0.95, seed: 0}
