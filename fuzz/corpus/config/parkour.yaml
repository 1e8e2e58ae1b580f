# The paper's Parkour experiment (§4.2, reference §5, §7): a classroom of 128 SAC students with
# random bodies (50 % walkers, 50 % climbers) and limb scales, trained with ALP-GMM, makes H; 64
# new students are then trained by 7 conditions for 10M steps, with the pre-test at 2M steps.
#   build/metaacl run configs/parkour.yaml --out results/parkour            # the full experiment
#   build/metaacl run configs/parkour.yaml --out results/parkour-125 --jobs 2 --set scale=125 \
#     --set eval_every=2500000 --set pretest_at=2500000 \
#     --set 'alp_gmm={fit_rate: 20, bootstrap: 20}' --set meta.lp_threshold=0.05   # reduced: 95 min
#   (ALP-GMM fits every 250 episodes and walkers play 2000-step episodes: a reduced run needs a
#   smaller alp_gmm.fit_rate, and its little progress a smaller δ_LP; README, "What a DRL
#   experiment costs".)
# `scale` divides every budget and the student counts (at least 2 students remain); SAC
# settings are not scaled. The full experiment is about 36 CPU-hours per student in the
# reference; see README for what ours costs.
name: parkour
seed: 1
scale: 1
env:
  name: parkour
  bodies: [walker, climber]
  leg_scale: random          # leg_s = round(U(0.5, 1), 2) per student
budget: 10000000             # env steps
eval_every: 500000           # one evaluation per 500k-step epoch
pretest_at: 2000000          # K_pre: the KC vector (225-task grid) goes to AGAIN and IN
meta:
  lp_threshold: 0.2
  knn: 3
  reward_window: 10
  time_period: 250
classroom:
  students: 128
  types: random
  random_ratio: 0.1
test:
  students: 64
sac:
  hidden_sizes: [400, 300]
  learning_rate: 0.001
  batch_size: 1000
  entropy_coefficient: 0.005
  discount: 0.99
  polyak: 0.995
  replay_capacity: 2000000
  start_steps: 10000
  train_frequency: 10
  threads: 1
conditions:
  - {name: AGAIN, teacher: again, curriculum: reward, selection: kc, random_ratio: 0.1, random_ratio_low: 0.0}
  - {name: IN, teacher: in, curriculum: reward, selection: kc, random_ratio: 0.1}
  - {name: AGAIN_RND, teacher: again, curriculum: reward, selection: random, random_ratio_low: 0.0}
  - {name: AGAIN_GT, teacher: again, curriculum: reward, selection: ground-truth, random_ratio_low: 0.0}
  # 0.5M more steps, for the test steps AGAIN spends on its pre-test (paper §4.2).
  - {name: ALP-GMM, teacher: alp-gmm, random_ratio: 0.1, budget: 10500000}
  - {name: ADR, teacher: adr, adr_steps: [0.1, 0.1], adr_queue: 20, adr_threshold: 0.76, adr_boundary_probability: 0.5}
  - {name: Random, teacher: random}
report:
  baseline: ALP-GMM
