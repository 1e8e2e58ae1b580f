# The paper's classroom-size experiment (§4.1, "Varying classroom sizes"): toy v2, where each of
# the 400 cells can be a student's start. A 400-student ALP-GMM classroom (one per type) builds H;
# AGAIN-R and IN-R are given 5%, 10%, 25%, 50% and 100% of it (the same seeded subset for every
# student) and train 96 test students, beside ALP-GMM.
name: toy_classroom_size
seed: 1
env: {name: toy, variant: v2}
budget: 200000
eval_every: 10000
pretest_at: 20000
meta: {lp_threshold: 0.2, knn: 5, reward_window: 10, time_period: 250}
classroom: {students: 400, types: each, random_ratio: 0.1}
history: classroom
test: {students: 96}
report: {baseline: ALP-GMM}
conditions:
  - {name: AGAIN-R_5%, teacher: again, curriculum: reward, selection: kc, history_portion: 0.05}
  - {name: AGAIN-R_10%, teacher: again, curriculum: reward, selection: kc, history_portion: 0.10}
  - {name: AGAIN-R_25%, teacher: again, curriculum: reward, selection: kc, history_portion: 0.25}
  - {name: AGAIN-R_50%, teacher: again, curriculum: reward, selection: kc, history_portion: 0.50}
  - {name: AGAIN-R_100%, teacher: again, curriculum: reward, selection: kc, history_portion: 1.0}
  - {name: IN-R_5%, teacher: in, curriculum: reward, selection: kc, history_portion: 0.05}
  - {name: IN-R_10%, teacher: in, curriculum: reward, selection: kc, history_portion: 0.10}
  - {name: IN-R_25%, teacher: in, curriculum: reward, selection: kc, history_portion: 0.25}
  - {name: IN-R_50%, teacher: in, curriculum: reward, selection: kc, history_portion: 0.50}
  - {name: IN-R_100%, teacher: in, curriculum: reward, selection: kc, history_portion: 1.0}
  - {name: ALP-GMM, teacher: alp-gmm, random_ratio: 0.1}
