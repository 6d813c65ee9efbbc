# A longer budget for the main job: `ppo-train --continuous`'s defaults with 4M agent steps instead
# of 2M, the learning rate annealed linearly to 0 over the whole budget. Of the evaluation episodes
# of the 2M runs, 78-85% drive all 1000 frames with a median score of ~865, i.e. ~96% of the tiles
# visited when time runs out: the policy is too slow to close the lap, which more training is the
# first thing to try against. Run: study run carracing_4m (two runs side by side on one core each,
# ~100 min per run on a 2-core Xeon VM), then score each run's model.bin on the 100 held-out tracks
# with ppo-eval --episodes 100.
name: carracing_4m
out: results/carracing_4m
description: >-
  PPO on CarRacing-v3 (continuous, pixels) with Kerb's defaults (Gaussian policy, half-width Nature
  CNN, 8 envs x 128 steps, lr 2.5e-4 annealed linearly to 0) over 4M agent steps. Scores are
  deterministic-policy returns on 10 held-out tracks every 100K steps.
base:
  env: carracing
  continuous: true
  # the main job's defaults when these runs were made (before gamma 0.995 and the annealed log std)
  gamma: 0.99
  log_std_schedule: learned
  log_std_final: -1.6
configs:
  - {name: gaussian_4m}
seeds: 2
budget: 4000000
eval: {every: 100000, episodes: 10}
workers: 2
threads: 1
collapse: {smooth: 3, final_window: 4, threshold: 300, delta: 0.3, floor: 0}
bootstrap: {reps: 20000, confidence: 0.95, seed: 0}
