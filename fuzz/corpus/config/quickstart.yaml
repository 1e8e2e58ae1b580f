# Quickstart: the Meta-ACL pipeline in about a minute on two cores.
# A classroom of ALP-GMM students builds the history H; new test students are then trained by
# AGAIN-R and IN-R (which reuse H through a pre-test at K_pre) and by ALP-GMM and Random.
name: quickstart
seed: 1
env: {name: toy, variant: v1}
budget: 200000      # episodes per student
eval_every: 10000
pretest_at: 20000   # K_pre: the KC vector (the 400 cell counts) is taken here
meta:
  lp_threshold: 0.2 # delta_LP: Gaussians kept in the curriculum priors
  knn: 5
classroom:
  students: 24
  types: each       # 6 students of each of the 4 types
history: classroom
test:
  students: 12
report:
  baseline: ALP-GMM
conditions:
  - {name: AGAIN-R, teacher: again, curriculum: reward, selection: kc, random_ratio_low: 0.02}
  - {name: IN-R, teacher: in, curriculum: reward, selection: kc}
  - {name: ALP-GMM, teacher: alp-gmm, random_ratio: 0.1}
  - {name: Random, teacher: random}
