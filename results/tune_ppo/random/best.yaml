# study tune studies/tune_ppo_random.yaml (random, 30 evaluations): trial 7
# objective (final_minus_drop) on the tuning seeds -166.0; on 5 fresh seeds -173.3 [-196.6, -156.4] vs the base config -285.7 [-469.8, -184.8]
env: pendulum
lr_schedule: constant
lr: 0.000228869
beta1: 0.791477
beta2: 0.996272
clip: 0.16569
entropy_coef: 0.0196081
