# One member of CarRacing's two-run recipe: the main job's defaults (gamma 0.995, log std annealed
# from -0.5 to -2, lr annealed to 0 over 2M agent steps) with the full Nature CNN (32-64-64
# channels, FC 512, 1.69M parameters) and a tanh-squashed Gaussian. A run alone varies by seed;
# two driving as one (ppo-eval --ensemble) are the recipe: scripts/carracing-pair.sh trains two
# seeds side by side, one core each (63-65 min on 2 AMD EPYC cores), and scores them as one.
#   ppo-train --continuous --config carracing_cnn --seed 1 --threads 1
# Measured in results/carracing_cnn/ (studies/carracing_cnn.yaml).
env: carracing
continuous: true
distribution: tanh_gaussian
cnn_width: 1
hidden: 512
