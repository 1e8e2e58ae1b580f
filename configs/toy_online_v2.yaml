# Beyond the paper (docs/beyond.md): a history that grows with every student taught, on toy v2
# (400 student types, one start cell each). No classroom: 496 students (toy_classroom_size's 400
# classroom + 96 test students) are taught one wave of 8 after another, in index order; each
# condition's H holds the trajectories of its own students of the earlier waves, and while H
# holds no eligible one AGAIN and IN teach as ALP-GMM. The fixed-classroom protocol at the same
# 496 students trained is configs/toy_classroom_size.yaml (AGAIN-R_100%, IN-R_100%, ALP-GMM).
# Measured: README "Beyond the paper"; docs/measurements/toy_online.md.
name: toy_online_v2
seed: 1
env: {name: toy, variant: v2}
budget: 200000
eval_every: 10000
pretest_at: 20000
meta: {lp_threshold: 0.2, knn: 5, reward_window: 10, time_period: 250}
history: online
test: {students: 496, types: random, wave: 8}
report: {baseline: ALP-GMM}
conditions:
  - {name: AGAIN-R, teacher: again, curriculum: reward, selection: kc, random_ratio_low: 0.02}
  - {name: IN-R, teacher: in, curriculum: reward, selection: kc}
  - {name: ALP-GMM, teacher: alp-gmm, random_ratio: 0.1}
