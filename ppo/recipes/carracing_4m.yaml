# The main job over twice its budget: CarRacing-v3 from pixels, continuous, with gamma 0.995 and the
# Gaussian's log std annealed linearly from -0.5 to -2 (sigma 0.61 -> 0.14), the learning rate
# annealed to 0 over 4M agent steps (16M frames). ~30 min on 2 AMD EPYC cores.
#   ppo-train --continuous --config carracing_4m
# Measured over three seeds in results/carracing_recipe/ (studies/carracing_recipe.yaml).
env: carracing
continuous: true
gamma: 0.995
log_std_init: -0.5
log_std_schedule: linear
log_std_final: -2.0
total_steps: 4000000
