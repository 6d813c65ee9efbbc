# Three more runs of the full-CNN recipe (`ppo-train --continuous --config carracing_cnn`), fresh
# seeds 12-14, three at once on the two cores (~90 min), to test a way of driving as one that never
# blends two members' actions. Averaging rescues nearly every track a member loses but loses 0-4
# tracks in 100 that every member drives well alone (carracing_cnn_triple), and those decide whether
# a pair passes (two trials of five so far).
# The value rule (ppo-eval --ensemble-rule value): one member drives at a time, the one whose critic
# (its value, scaled back to the true reward's units) rates the current frames highest, and the
# driver changes only when another member's value beats it by a margin. With exact values, taking
# at every state the member of highest value does at least as well as the best member from every
# state; the critics are estimates, so this is a test, not a proof.
# Decided before the runs are scored:
# - The value rule's scales and margin are fixed on the pair 3 + 4's validation tracks (1e9..) and
#   committed before any of seeds 12-14 is scored.
# - On the 100 held-out tracks (2e9..), each run alone, the three pairs and the triple are scored
#   with the mean rule and with the value rule. An ensemble passes at >= 880 with std <= 60.
# - The pair 12 + 13 with the mean rule is the pair recipe's sixth trial. The two of 12-14 with the
#   best validation scores alone, as one (mean rule), is reported as the pick a user could make.
# - The value rule replaces the mean as the recipe's rule if, over the three pairs and the triple,
#   it passes more of them than the mean does and fails none that the mean passes; the 3e9.. and
#   the validation tracks are reported beside it.
# Fixed on the pair 3 + 4's validation tracks before any of seeds 12-14 was scored
# (results/carracing_cnn_value/value_rule_tuning/): each run's scale from ppo-eval --fit-value-scale
# on its validation tracks (seeds 3, 4: 137.6, 148.9), and margin 0, the best of 0, 5, 10, 20, 40
# and 80 (849.4 +- 48.9; the mean rule 867.0 +- 93.1, seed 3 alone 875.4 +- 43.8). Seed 4's scaled
# values exceed seed 3's nearly everywhere, so it drives 99.9% of the steps though it is the weaker
# run alone (848.8 +- 49.8): the critics' levels differ by more than the states do. Subtracting
# each run's mean scaled value on its own validation episodes (--value-offsets 500.0 565.1) levels
# them (the drivers change hands 130-9073 times in 100 episodes for margins 40-0), and is at best
# 868.6 +- 48.3 (margin 40), below seed 3 alone, which a larger margin approaches: not carried on.
# Scored: the pair 12 + 13 880.3 +- 58.2 passes (the pair passes three trials of six); the triple
# 881.6 +- 41.1 passes; 12 + 14 passes, 13 + 14 (the validation pick) fails at 878.8 +- 42.5. The
# value rule fails all four (850.1-868.8, below the mean rule on each): the mean stays. The runs
# took 95.8-97.9 min, three at once on the two cores.
# Run: study run carracing_cnn_value (three runs at once, one thread each), then score with
# ppo-eval --checkpoint A --ensemble B [C] --episodes 100 --threads 1 [--ensemble-rule value].
name: carracing_cnn_value
out: results/carracing_cnn_value
description: >-
  PPO on CarRacing-v3 (continuous, pixels) on the main job's defaults (gamma 0.995, 8 envs x 128
  steps, lr 2.5e-4 annealed to 0 over 2M agent steps, log std annealed from -0.5 to -2) with a
  tanh-squashed Gaussian and the full Nature CNN (32-64-64 channels, FC 512), seeds 12-14, trained
  three at once to drive as one. Scores are deterministic-policy returns on 10 held-out tracks
  every 100K steps.
base:
  env: carracing
  continuous: true
configs:
  - {name: cnn1, distribution: tanh_gaussian, cnn_width: 1, hidden: 512}
seeds: [12, 13, 14]
budget: 2000000
eval: {every: 100000, episodes: 10}
workers: 3
threads: 1
collapse: {smooth: 3, final_window: 4, threshold: 300, delta: 0.3, floor: 0}
bootstrap: {reps: 20000, confidence: 0.95, seed: 0}
