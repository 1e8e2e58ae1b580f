# Every condition option and shared teacher setting at a value other than its default: the
# saved-config golden test (saved_config_golden_test.cpp) pins how each is written.
name: every_option
seed: 7
env: {name: toy, variant: v2}
budget: 30000
eval_every: 1000
pretest_at: 2000
meta: {lp_threshold: 0.3, knn: 3, reward_window: 12, time_period: 300}
alp_gmm: {fit_rate: 120, bootstrap: 80}
classroom: {students: 10, types: each, random_ratio: 0.2, budget: 20000}
test: {students: 4, types: each}
report: {baseline: ALP-GMM}
conditions:
  - {name: ALP-GMM, teacher: alp-gmm, random_ratio: 0.15}
  - {name: Random, teacher: random, budget: 25000}
  - {name: ADR, teacher: adr, adr_steps: [0.1, 0.2], adr_threshold: 0.5, adr_queue: 7,
     adr_boundary_probability: 0.4}
  - {name: AGAIN-T, teacher: again, curriculum: time, selection: random, random_ratio: 0.05,
     random_ratio_low: 0.01, history_portion: 0.5}
  - {name: AGAIN-R-kNN, teacher: again, curriculum: reward, relay_after: 300, end_pool: 3}
  - {name: IN-P, teacher: in, curriculum: pool, selection: ground-truth, end_pool: 2}
