# The full Nature CNN. The main job trains the half-width network (16-32-32 channels, FC 256, 424k
# parameters) because two cores train it in under an hour; CleanRL, SB3 and the report's recipes
# use the full one (32-64-64 channels, FC 512, 1.69M parameters). A tanh run's quality is set late
# and differs by seed (the 24 tanh runs: 734.5-887.5), as if the network had little room to spare
# for the tracks it loses. cnn_width: 1 and hidden: 512 make it the full network; otherwise
# carracing_tanh's config (the main job's defaults with a tanh-squashed Gaussian). A run costs
# ~2.4x a half-width one (591 against 1,445 agent steps/s on one core, the first 16K steps).
# Decided before the runs are scored: the 24 tanh runs alone score 843.8 on average over the 100
# held-out tracks (std 31.9 across runs). Two runs of the full network averaging >= 880 keep it
# (a run of 2.4x the cost must pass the bar on its own to be a recipe in two hours), under 866.4
# (one standard error of a two-run mean above 843.8) drop it, and between the two take two more
# seeds and apply carracing_bar's four-run rule (keep >= 875.7, else drop).
# Scored: 877.5 +- 57.2 and 792.0 +- 162.5 (two-run mean 834.7): dropped as a single-run recipe. The
# two driving as one (ppo-eval --ensemble, their deterministic actions averaged) scored 892.3 +- 38.8
# on the same held-out tracks, where two tanh runs of the half-width network as one scored 867-882.
# That figure was read after the fact, so it is a question, not a result: seeds 3-6 make two fresh
# pairs (3 + 4, 5 + 6; a pair takes ~60 min of the two cores, so two pairs fit the two hours),
# decided before they are scored: a pair passes if, driving as one, it scores >= 880 with
# std <= 60 on the 100 held-out tracks (2e9..); the tracks 3e9.. and the validation tracks are
# reported beside it.
# Run: study run carracing_cnn (two runs side by side on one core each), then score each run's
# model.bin on the 100 held-out tracks and the 100 validation tracks with ppo-eval --episodes 100.
name: carracing_cnn
out: results/carracing_cnn
description: >-
  PPO on CarRacing-v3 (continuous, pixels) on the main job's defaults (gamma 0.995, 8 envs x 128
  steps, lr 2.5e-4 annealed to 0 over 2M agent steps, log std annealed from -0.5 to -2) with a
  tanh-squashed Gaussian and the full Nature CNN (32-64-64 channels, FC 512) instead of the
  half-width one. Scores are deterministic-policy returns on 10 held-out tracks every 100K steps.
base:
  env: carracing
  continuous: true
configs:
  - {name: cnn1, distribution: tanh_gaussian, cnn_width: 1, hidden: 512}
seeds: 6
budget: 2000000
eval: {every: 100000, episodes: 10}
workers: 2
threads: 1
collapse: {smooth: 3, final_window: 4, threshold: 300, delta: 0.3, floor: 0}
bootstrap: {reps: 20000, confidence: 0.95, seed: 0}
