# PPO with CleanRL's continuous-control recipe on the four MuJoCo tasks, 1M agent steps each,
# against CleanRL's published 1M-step returns (ppo_continuous_action, v4, 3 seeds):
# HalfCheetah 1442.6 +- 46.0, Walker2d 2288.0 +- 571.8, Hopper 2382.9 +- 271.7 (Ant: rl-zoo 1327, v3).
# Run: study run mujoco_cleanrl   (20 runs, about 40 minutes on 2 cores)
name: mujoco_cleanrl
out: results/mujoco-ppo
description: >-
  PPO (ppo/recipes/cleanrl.yaml: 64x64 tanh actor and critic, 2048-step rollouts, observation and
  reward normalisation) on Gymnasium's v4 Hopper, Walker2d, HalfCheetah and Ant. Scores are
  deterministic-policy returns over 10 held-out reset seeds, the same at every evaluation.
base:
  recipe: cleanrl
configs:
  - {name: hopper, env: hopper}
  - {name: walker2d, env: walker2d}
  - {name: halfcheetah, env: halfcheetah}
  - {name: ant, env: ant}
seeds: 5
budget: 1000000
eval: {every: 50000, episodes: 10}
workers: 2
threads: 1
# One rule for four reward scales: a run "learnt" once it passed 500, and collapsed if it ends
# more than half of its peak below it.
collapse: {smooth: 3, final_window: 3, threshold: 500, delta: 0.5, floor: 0}
bootstrap: {reps: 20000, confidence: 0.95, seed: 0}
