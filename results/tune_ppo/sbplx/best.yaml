# study tune studies/tune_ppo.yaml (LN_SBPLX, 30 evaluations): trial 3
# objective (final_minus_drop) on the tuning seeds -159.4; on 5 fresh seeds -167.8 [-178.4, -157.3] vs the base config -285.7 [-469.8, -184.8]
env: pendulum
lr_schedule: constant
lr: 0.000316228
beta1: 0.968377
beta2: 0.999
clip: 0.2
entropy_coef: 0
