# CarRacing's best recipe: the full-CNN recipe (carracing_cnn: the main job's defaults with the full
# Nature CNN and a tanh-squashed Gaussian) with the skip aid at k = 5. The learner loses five more
# tile rewards for each tile the car passes without a wheel on it (a cut corner), at the step it
# does; evaluation scores the true reward. Runs alone finish 37-65% of their laps (the recipe
# without the aid 3-38%); two or three driving as one (ppo-eval --ensemble) are the recipe:
# scripts/carracing-ensemble.sh with RECIPE=carracing_cnn_skips trains them at once, one thread
# each (two: ~65 min, three: ~90 min on 2 AMD EPYC cores), and scores them as one.
#   ppo-train --continuous --config carracing_cnn_skips --seed 1 --threads 1
# Measured in results/carracing_cnn_skips/ (studies/carracing_cnn_skips.yaml).
env: carracing
continuous: true
distribution: tanh_gaussian
cnn_width: 1
hidden: 512
skip_penalty: 5
