# The paper's toy-environment table (appendix, "Experiments on the toy environment"):
# a 128-student ALP-GMM classroom (v1, 4 student types) builds H; 48 test students are then
# trained for 200k episodes by 15 conditions. KC-based selection pre-tests at 20k episodes.
# Paper: AGAIN-R 98.8 ± 4.8, IN-R 91.4 ± 3.4, ALP-GMM 84.6 ± 3.4, ADR 14.9 ± 27.4, Random 10.0 ± 0.8.
name: toy_table
seed: 1
env: {name: toy, variant: v1}
budget: 200000
eval_every: 10000
pretest_at: 20000
meta: {lp_threshold: 0.2, knn: 5, reward_window: 10, time_period: 250}
classroom: {students: 128, types: random, random_ratio: 0.1}
history: classroom
test: {students: 48}
report: {baseline: ALP-GMM}
conditions:
  - {name: AGAIN-R, teacher: again, curriculum: reward, selection: kc, random_ratio_low: 0.02}
  - {name: AGAIN-R_RND, teacher: again, curriculum: reward, selection: random, random_ratio_low: 0.02}
  - {name: AGAIN-R_GT, teacher: again, curriculum: reward, selection: ground-truth, random_ratio_low: 0.02}
  - {name: IN-R, teacher: in, curriculum: reward, selection: kc}
  - {name: IN-R_RND, teacher: in, curriculum: reward, selection: random}
  - {name: IN-R_GT, teacher: in, curriculum: reward, selection: ground-truth}
  - {name: AGAIN-T, teacher: again, curriculum: time, selection: kc, random_ratio_low: 0.02}
  - {name: AGAIN-T_RND, teacher: again, curriculum: time, selection: random, random_ratio_low: 0.02}
  - {name: AGAIN-T_GT, teacher: again, curriculum: time, selection: ground-truth, random_ratio_low: 0.02}
  - {name: IN-T, teacher: in, curriculum: time, selection: kc}
  - {name: IN-T_RND, teacher: in, curriculum: time, selection: random}
  - {name: IN-T_GT, teacher: in, curriculum: time, selection: ground-truth}
  - {name: AGAIN-P, teacher: again, curriculum: pool, selection: kc, random_ratio_low: 0.02}
  - {name: AGAIN-P_RND, teacher: again, curriculum: pool, selection: random, random_ratio_low: 0.02}
  - {name: AGAIN-P_GT, teacher: again, curriculum: pool, selection: ground-truth, random_ratio_low: 0.02}
  - {name: IN-P, teacher: in, curriculum: pool, selection: kc}
  - {name: IN-P_RND, teacher: in, curriculum: pool, selection: random}
  - {name: IN-P_GT, teacher: in, curriculum: pool, selection: ground-truth}
  - {name: ALP-GMM, teacher: alp-gmm, random_ratio: 0.1}
  - {name: ADR, teacher: adr, adr_steps: [0.05, 0.1], adr_threshold: 1.0, adr_queue: 10, adr_boundary_probability: 0.5}
  - {name: Random, teacher: random}
