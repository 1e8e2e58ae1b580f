# Trying AGAIN on the parametric BipedalWalker (paper §4.3 and its appendix; reference §3.8):
# one student at a time, no history. A first run trains it with ALP-GMM (10 %) for 10M steps;
# its own trajectory gives the curriculum priors of a second run of 10M steps, from scratch or
# fine-tuned from the first run's networks. ALP-GMM, Oracle and Random run for 20M steps; the
# first run is the first half of the ALP-GMM condition's run (same student, same seed).
# 30 students per body: the short walker (legs 17/30) and the default walker.
#   build/metaacl run configs/bipedal_walker.yaml --out results/bipedal-walker
#   build/metaacl run configs/bipedal_walker.yaml --set scale=100 --out results/bw-100
name: bipedal_walker
seed: 1
scale: 1
env:
  name: bipedal-walker
  bodies: [short-walker, walker]
budget: 20000000
eval_every: 500000
pretest_at: 2000000          # unused here: selection is `self`
meta:
  lp_threshold: 0.1          # run.py's loader for trying AGAIN (reference §9.4; AGAIN uses 0.2)
  reward_window: 10
  time_period: 250
classroom:
  paired: true               # one first run per test student
  budget: 10000000
  random_ratio: 0.1
test:
  students: 60
  types: each                # students 0, 2, 4... short walkers; 1, 3, 5... default walkers
sac:
  hidden_sizes: [400, 300]
  batch_size: 1000
  start_steps: 10000
  threads: 1
conditions:
  - {name: AGAIN-R, teacher: again, curriculum: reward, selection: self, random_ratio_low: 0.02, budget: 10000000}
  - {name: AGAIN-R(fine-tune), teacher: again, curriculum: reward, selection: self, random_ratio_low: 0.02, budget: 10000000, fine_tune: true}
  - {name: IN-R, teacher: in, curriculum: reward, selection: self, budget: 10000000}
  - {name: IN-R(fine-tune), teacher: in, curriculum: reward, selection: self, budget: 10000000, fine_tune: true}
  - {name: AGAIN-T, teacher: again, curriculum: time, selection: self, random_ratio_low: 0.02, budget: 10000000}
  - {name: AGAIN-T(fine-tune), teacher: again, curriculum: time, selection: self, random_ratio_low: 0.02, budget: 10000000, fine_tune: true}
  - {name: IN-T, teacher: in, curriculum: time, selection: self, budget: 10000000}
  - {name: IN-T(fine-tune), teacher: in, curriculum: time, selection: self, budget: 10000000, fine_tune: true}
  - {name: AGAIN-P, teacher: again, curriculum: pool, selection: self, random_ratio_low: 0.02, budget: 10000000}
  - {name: AGAIN-P(fine-tune), teacher: again, curriculum: pool, selection: self, random_ratio_low: 0.02, budget: 10000000, fine_tune: true}
  - {name: IN-P, teacher: in, curriculum: pool, selection: self, budget: 10000000}
  - {name: IN-P(fine-tune), teacher: in, curriculum: pool, selection: self, budget: 10000000, fine_tune: true}
  - {name: ALP-GMM, teacher: alp-gmm, random_ratio: 0.1}
  - {name: Oracle, teacher: oracle, oracle_threshold: 0.76}
  - {name: Random, teacher: random}
report:
  baseline: ALP-GMM
