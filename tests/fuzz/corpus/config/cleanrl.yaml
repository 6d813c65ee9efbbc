# CleanRL's ppo_continuous_action.py defaults, for the MuJoCo tasks (any float-observation task).
#   ppo-train --env hopper --config cleanrl      (or --config ppo/recipes/cleanrl.yaml)
# Separate 64x64 tanh actor and critic, orthogonal init (sqrt 2; 0.01 policy head, 1 value head),
# state-independent log std from 0, one env, 2048-step rollouts, 32 minibatches of 64, 10 epochs,
# Adam eps 1e-5 at 3e-4 annealed linearly to 0, GAE (0.99, 0.95), clip 0.2 with the value loss
# clipped too, value weight 0.5, no entropy bonus, gradient norm 0.5; observations normalised by a
# running mean and variance and clipped to +-10, rewards scaled by the running std of the discounted
# return and clipped to +-10; actions sampled from the Gaussian and clipped to the bounds.
# One difference: Kerb bootstraps V(final obs) at the time limit, where CleanRL treats it as an end.
trunk: mlp
mlp_hidden: [64, 64]
activation: tanh
init: orthogonal
shared_trunk: false
distribution: gaussian
log_std_init: 0
num_envs: 1
rollout_steps: 2048
epochs: 10
minibatches: 32
gamma: 0.99
gae_lambda: 0.95
clip: 0.2
clip_value: true
value_coef: 0.5
entropy_coef: 0
max_grad_norm: 0.5
target_kl: 0
norm_adv: true
optimizer: adam_ppo
lr: 3e-4
lr_schedule: linear
weight_decay: 0
norm_obs: true
obs_clip: 10
scale_rewards: true
reward_clip: 10
total_steps: 1000000
