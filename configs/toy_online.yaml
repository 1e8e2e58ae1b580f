# Beyond the paper (docs/beyond.md): a history that grows with every student taught. No
# classroom: 176 students (toy_table's 128 classroom + 48 test students) are taught one wave of
# 8 after another, in index order; each condition's H holds the trajectories of its own
# students of the earlier waves, and while H holds no eligible one AGAIN and IN teach as ALP-GMM.
# The fixed-classroom protocol at the same 176 students trained is configs/toy_beyond.yaml (128
# ALP-GMM classroom students, then 48 test students per condition). v2: configs/toy_online_v2.yaml.
# Measured: README "Beyond the paper"; docs/measurements/toy_online.md.
name: toy_online
seed: 1
env: {name: toy, variant: v1}
budget: 200000
eval_every: 10000
pretest_at: 20000
meta: {lp_threshold: 0.2, knn: 5, reward_window: 10, time_period: 250}
history: online
test: {students: 176, wave: 8}
report: {baseline: ALP-GMM}
conditions:
  - {name: AGAIN-R, teacher: again, curriculum: reward, selection: kc, random_ratio_low: 0.02}
  - {name: AGAIN-R-kNN, teacher: again, curriculum: reward, selection: kc, random_ratio_low: 0.02, relay_after: 2000}
  - {name: IN-R, teacher: in, curriculum: reward, selection: kc}
  - {name: IN-R-kNN, teacher: in, curriculum: reward, selection: kc, relay_after: 2000, end_pool: 19}
  - {name: ALP-GMM, teacher: alp-gmm, random_ratio: 0.1}
