# Finer control for the corners. The evaluation episodes that miss their lap have cut or run wide
# of one or two bends (results/carracing_skips): ~12 tiles lost, ~45 points. The main job acts every
# 4 frames (12.5 Hz); CarRacing's records (World Models, AttentionAgent) act on every frame and
# rl-zoo's PPO every 2nd. This study halves the frame skip and keeps the learner's time constants in
# frames (gamma 0.995 -> 0.9975, GAE lambda 0.95 -> 0.975: the same discount per second of driving)
# and its budget in frames (4M agent steps = 8M frames, the main job's 2M x 4), so it makes twice
# the main job's updates. Evaluation: Gymnasium's rules and the true reward, as always.
# Run: study run carracing_frameskip (two runs side by side on one core each), then score each
# run's model.bin on the 100 held-out tracks with ppo-eval --episodes 100.
name: carracing_frameskip
out: results/carracing_frameskip
description: >-
  PPO on CarRacing-v3 (continuous, pixels) on the main job's defaults (the Gaussian's log std
  annealed to -2, half-width Nature CNN, 8 envs x 128 agent steps, lr 2.5e-4 annealed to 0) acting
  every 2nd frame instead of every 4th, with gamma 0.9975 and GAE lambda 0.975, over 4M agent steps
  (8M frames, as the main job's 2M). Scores are deterministic-policy returns on 10 held-out tracks
  every 200K agent steps.
base:
  env: carracing
  continuous: true
configs:
  - {name: frame_skip_2, frame_skip: 2, gamma: 0.9975, gae_lambda: 0.975}
seeds: 2
budget: 4000000
eval: {every: 200000, episodes: 10}
workers: 2
threads: 1
collapse: {smooth: 3, final_window: 4, threshold: 300, delta: 0.3, floor: 0}
bootstrap: {reps: 20000, confidence: 0.95, seed: 0}
