# Beyond the paper (docs/beyond.md): AGAIN and IN with priors from several neighbours, on the
# toy_table classroom (same seed, classroom and test students: the AGAIN-R, IN-R and ALP-GMM
# rows are those of configs/toy_table.yaml). Two mechanisms, each a condition key:
#   relay_after: N  when IN-R's reward window has not reached μ_r for N niche-sampled episodes,
#                   continue on the next candidate's curriculum, at its first GMM fitted at or
#                   after the episode of the stalled one (candidates: the k nearest by j_s, then
#                   the rest of H by KC distance);
#   end_pool: M     when IN reaches the last GMM, add the last GMMs of the next M candidates.
# Measured: README "Beyond the paper"; other classroom seeds with --set seed=2, --set seed=3.
name: toy_beyond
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
  - {name: AGAIN-R-kNN, teacher: again, curriculum: reward, selection: kc, random_ratio_low: 0.02, relay_after: 2000}
  - {name: IN-R, teacher: in, curriculum: reward, selection: kc}
  - {name: IN-R-kNN, teacher: in, curriculum: reward, selection: kc, relay_after: 2000, end_pool: 19}
  # Ablations: each mechanism alone, and the end pool with AGAIN.
  - {name: IN-R-relay, teacher: in, curriculum: reward, selection: kc, relay_after: 2000}
  - {name: IN-R-pool, teacher: in, curriculum: reward, selection: kc, end_pool: 19}
  - {name: AGAIN-R-kNN-pool, teacher: again, curriculum: reward, selection: kc, random_ratio_low: 0.02, relay_after: 2000, end_pool: 19}
  - {name: ALP-GMM, teacher: alp-gmm, random_ratio: 0.1}
