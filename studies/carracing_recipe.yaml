# The candidate recipe for the main job, at twice its budget: gamma 0.995 and the Gaussian's log std
# annealed linearly from -0.5 to -2 (sigma 0.61 -> 0.14) instead of learned, the two changes of
# studies/carracing_laps.yaml that scored best on the 100 held-out tracks at 2M steps, over 4M agent
# steps with the learning rate annealed to 0 over the whole budget. One run at a time on two
# threads (~65 min per run on a 2-core Xeon VM; `study run carracing_recipe --only
# gamma_0.995_logstd_2_4m-s1` runs one seed), then score each run's model.bin on the 100 held-out
# tracks with ppo-eval --episodes 100.
name: carracing_recipe
out: results/carracing_recipe
description: >-
  PPO on CarRacing-v3 (continuous, pixels): Kerb's defaults (half-width Nature CNN, 8 envs x 128
  steps, lr 2.5e-4 annealed linearly to 0) with gamma 0.995 and a linearly annealed log std, over
  4M agent steps. Scores are deterministic-policy returns on 10 held-out tracks every 100K steps.
base:
  env: carracing
  continuous: true
configs:
  - {name: gamma_0.995_logstd_2_4m, gamma: 0.995, log_std_schedule: linear, log_std_final: -2.0}
seeds: 3
budget: 4000000
eval: {every: 100000, episodes: 10}
workers: 1
threads: 2
collapse: {smooth: 3, final_window: 4, threshold: 300, delta: 0.3, floor: 0}
bootstrap: {reps: 20000, confidence: 0.95, seed: 0}
