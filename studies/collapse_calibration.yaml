# Calibration data of the collapse regression tests (tests/collapse/): the healthy recipes and the
# deliberately broken variants over several seeds, at the tests' own budget. The thresholds and
# margins written in tests/collapse/test_collapse.cpp come from this study's runs.csv.
# Run: study run collapse_calibration   (about 4 minutes on 2 cores)
name: collapse_calibration
description: >-
  Pendulum-v1, 200K agent steps, Kerb's Pendulum defaults (linear lr 1e-3). Two healthy optimizers,
  broken variants, and controls for the variants that change other settings; the tests assert
  that the healthy recipes learn and do not collapse and that the detector fires on the broken
  variants that break this task.
base: {env: pendulum}
configs:
  - {name: adam_ppo}
  - {name: nonstationary_adam, optimizer: nonstationary_adam}
  - {name: broken_flip_advantage, fault: flip_advantage}
  - {name: broken_no_clip_lr0.01, clip: 1000000, lr: 0.01}
  - {name: broken_no_truncation_bootstrap, fault: no_truncation_bootstrap}
  - {name: broken_beta2_0.5_below_beta1_0.99, beta1: 0.99, beta2: 0.5}
  # The two above still learn at these settings; these make the same breakages bite, each with
  # its control (the same settings, nothing broken):
  - {name: control_gamma0.999, gamma: 0.999}
  - {name: broken_no_truncation_bootstrap_gamma0.999, gamma: 0.999, fault: no_truncation_bootstrap}
  - {name: control_ns_adam_constant_lr0.003, beta1: 0.99, beta2: 0.99, lr_schedule: constant, lr: 0.003}
  - {name: broken_beta2_0.1_below_beta1_0.99_constant_lr0.003, beta1: 0.99, beta2: 0.1, lr_schedule: constant, lr: 0.003}
seeds: 5
budget: 200000
eval: {every: 10000, episodes: 5}
workers: 2
threads: 1
collapse: {smooth: 3, final_window: 3, threshold: -400, delta: 0.3, floor: -1400}
bootstrap: {reps: 10000}
baseline: adam_ppo
