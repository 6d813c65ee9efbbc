# More seeds of the tanh-squashed Gaussian, to drive as ensembles of six. The tanh runs driving as
# one (ppo-eval --ensemble: the members' deterministic actions averaged) lose fewer tracks the more
# members they have: of carracing_tanh's four 2M runs and carracing_tanh_4m's three 4M runs, every
# six of the seven score 881.7-890.4 with a spread of 23-38 over the 100 held-out tracks, the four
# 2M runs 877.0 +- 58.4. This study trains seeds 5-24 of carracing_tanh's config (the main job's
# defaults with distribution: tanh_gaussian, 2M agent steps), so that with carracing_tanh's seeds
# 1-4 there are three ensembles of six: seeds 1-6, 7-12 and 13-18. Seeds 19-24 complete the third
# trial of the best five of eight chosen on the validation tracks (seeds 1-8, 9-16, 17-24;
# scripts/ensemble-by-validation.sh).
# Run: study run carracing_tanh_ensemble (two runs side by side on one core each), then score each
# ensemble on the 100 held-out tracks with ppo-eval --ensemble --episodes 100.
name: carracing_tanh_ensemble
out: results/carracing_tanh_ensemble
description: >-
  PPO on CarRacing-v3 (continuous, pixels) on the main job's defaults (gamma 0.995, half-width
  Nature CNN, 8 envs x 128 steps, lr 2.5e-4 annealed to 0 over 2M agent steps, log std annealed
  from -0.5 to -2) with a tanh-squashed Gaussian, seeds 5-24 (carracing_tanh has seeds 1-4).
  Scores are deterministic-policy returns on 10 held-out tracks every 100K steps.
base:
  env: carracing
  continuous: true
configs:
  - {name: tanh, distribution: tanh_gaussian}
seeds: [5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24]
budget: 2000000
eval: {every: 100000, episodes: 10}
workers: 2
threads: 1
collapse: {smooth: 3, final_window: 4, threshold: 300, delta: 0.3, floor: 0}
bootstrap: {reps: 20000, confidence: 0.95, seed: 0}
