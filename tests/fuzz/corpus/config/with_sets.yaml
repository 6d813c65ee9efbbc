env: hopper
lr: 3e-4
mlp_hidden: [64, 64]
---
seed=3
total_steps=2e6
norm_adv_over=batch
