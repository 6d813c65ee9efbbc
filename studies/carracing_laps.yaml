# What makes the main job finish its laps. Of the evaluation episodes of the 2M runs, 78-85% drive
# all 1000 frames with a median score of ~865, i.e. ~96% of the tiles visited when time runs out:
# the car is too slow to close the lap. Each config changes one thing against `ppo-train
# --continuous`'s defaults (the `gaussian` config), two seeds each, all made by one binary. Run:
# study run carracing_laps (two runs side by side on one core each, ~55 min per pair on a 2-core
# Xeon VM), then score each run's model.bin on the 100 held-out tracks with ppo-eval --episodes 100.
name: carracing_laps
out: results/carracing_laps
description: >-
  PPO on CarRacing-v3 (continuous, pixels) with Kerb's defaults (Gaussian policy, half-width Nature
  CNN, 8 envs x 128 steps, lr 2.5e-4 annealed linearly to 0 over 2M agent steps), one change per
  config. Scores are deterministic-policy returns on 10 held-out tracks every 100K steps.
base:
  env: carracing
  continuous: true
  # the main job's defaults when these runs were made (before gamma 0.995 and the annealed log std)
  gamma: 0.99
  log_std_schedule: learned
  log_std_final: -1.6
configs:
  - {name: gaussian}
  # gamma 0.995: the worst tracks are lost to a spin or an overshot corner after which the car
  # never recovers (it drives the lap backwards or circles on the grass), so a crash costs every
  # tile that was left; a longer horizon weighs that cost more against the speed that risks it.
  - {name: gamma_0.995, gamma: 0.995}
  # The progress plane, on gamma 0.995: the car cannot see that it drives the lap backwards or has
  # lost the road, but its reward has stopped; an input channel of the steps since the last new
  # tile (saturating at 25, 100 frames) lets the policy learn to turn round or search. With gamma
  # 0.995, 12 of each run's 13-14 tracks under 750 are lost driving backwards.
  - {name: gamma_0.995_progress_25, gamma: 0.995, progress_plane: 25}
  # The wrong-way aid, on gamma 0.995: in training only, a car that drives the lap backwards for
  # 10 agent steps ends its episode as a crash. Driving backwards looks like driving forwards, so
  # the critic values the states after a spin as it values good driving, and the spin that causes
  # them is hardly blamed; ending the episode there makes their value nothing.
  - {name: gamma_0.995_wrongway_10, gamma: 0.995, wrong_way_steps: 10}
  # The log std annealed instead of learned, on gamma 0.995: the learned std is still 0.42-0.53
  # per action when training ends, so the policy is trained under much noise and scored without
  # it; here the noise shrinks linearly from the default's sigma 0.61 (log -0.5) to 0.14 (log -2).
  - {name: gamma_0.995_logstd_2, gamma: 0.995, log_std_schedule: linear, log_std_final: -2.0}
seeds: 2
budget: 2000000
eval: {every: 100000, episodes: 10}
workers: 2
threads: 1
collapse: {smooth: 3, final_window: 4, threshold: 300, delta: 0.3, floor: 0}
bootstrap: {reps: 20000, confidence: 0.95, seed: 0}
baseline: gaussian
