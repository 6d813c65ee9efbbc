# Tune PPO on CarRacing continuous with a budget that fits one long background run: 12 points of
# 2 seeds x 300K agent steps (about 7 machine-hours at ~500 agent steps/s on one core), then the best
# point and the base config on 3 fresh seeds. Subplex over the learning rate, Adam's betas and the
# clip range; collapse-aware objective. Run: study tune tune_carracing
# A point's two seeds train side by side, one core each (workers: 2): ~3.5 hours on a free 2-core
# machine, resumable from trials.csv after an interruption.
name: tune_carracing
# gamma and the log std as the main job's defaults were when the tuning ran
base: {env: carracing, continuous: true, lr_schedule: constant, beta1: 0.9, beta2: 0.999, gamma: 0.99,
       log_std_schedule: learned, log_std_final: -1.6}
search:
  lr: {min: 5e-5, max: 1e-3, scale: log}
  beta1: {min: 0.8, max: 0.995, scale: log1m}
  beta2: {min: 0.9, max: 0.9999, scale: log1m}
  clip: {min: 0.1, max: 0.3}
algorithm: LN_SBPLX
max_evals: 12
objective: final_minus_drop
drop_weight: 0.5
failure_score: -100
initial_step: 0.3
seeds: [1, 2]
fresh_seeds: [101, 102, 103]
budget: 300000
eval: {every: 50000, episodes: 5}
workers: 2
threads: 1
out: results/tune_carracing
collapse: {smooth: 2, final_window: 2, threshold: 300, delta: 0.3, floor: 0}
