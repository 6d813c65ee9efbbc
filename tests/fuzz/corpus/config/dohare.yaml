# Dohare, Lan & Mahmood's PPO for the MuJoCo collapse experiments (loss-of-plasticity, cfg/*/std.yml).
#   ppo-train --env ant --config dohare
# Separate 256x256 ReLU actor and critic with LeCun-normal init, state-independent log std from 0,
# one env, 2048-step rollouts, 16 minibatches of 128, 10 epochs, one Adam (0.9, 0.999, eps 1e-8)
# over both networks at a constant 1e-4, value loss weight 1 (unclipped here: the setups we read do
# not say), no gradient clipping,
# no observation or reward normalisation. Their non-stationary Adam: --set beta1=0.99 --set
# beta2=0.99; their L2 config adds --set weight_decay=1e-3 (coupled, as torch.optim.Adam's).
trunk: mlp
mlp_hidden: [256, 256]
activation: relu
init: lecun
shared_trunk: false
distribution: gaussian
log_std_init: 0
num_envs: 1
rollout_steps: 2048
epochs: 10
minibatches: 16
gamma: 0.99
gae_lambda: 0.95
clip: 0.2
clip_value: false
value_coef: 1
entropy_coef: 0
max_grad_norm: 0
target_kl: 0
norm_adv: true
norm_adv_over: batch
optimizer: adam
lr: 1e-4
lr_schedule: constant
weight_decay: 0
norm_obs: false
scale_rewards: false
reward_clip: 0
