# study tune studies/tune_carracing.yaml (LN_SBPLX, 12 evaluations): trial 8
# objective (final_minus_drop) on the tuning seeds 580.8; on 3 fresh seeds 435.0 [364.9, 506.2] vs the base config 403.9 [313.1, 530.1]
env: carracing
continuous: true
lr_schedule: constant
lr: 0.000159509
beta1: 0.966934
beta2: 0.999
clip: 0.2
