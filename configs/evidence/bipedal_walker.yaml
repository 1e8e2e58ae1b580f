# Issue 31, evidence 2: one default walker (legs 34/30) on the parametric BipedalWalker with
# stumps, trained by ALP-GMM (ρ_rnd 10 %, fit every 250 episodes after 250 random ones) with the
# paper's SAC settings (the Parkour ones, app. "Trying AGAIN"; fp32) for 5M env steps, scored
# every 500k steps by the % of the 100 fixed test tracks with return > 230.
# No classroom: the one run is test student 0 of the only condition. Started, resumed and
# reported by scripts/evidence (docs/drl_evidence.md); by hand:
#   build/metaacl run configs/evidence/bipedal_walker.yaml --out results/evidence/bipedal_walker
name: evidence_bipedal_walker
seed: 1
env:
  name: bipedal-walker
  bodies: [walker]
budget: 5000000              # env steps
eval_every: 500000           # one test-set evaluation per 500k-step epoch (and at 0)
pretest_at: 500000           # unused: no condition selects by KC vector
checkpoint_every: 250000     # env steps between two mid-run checkpoints
classroom:
  students: 0
test:
  students: 1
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
  precision: fp32
conditions:
  - {name: ALP-GMM, teacher: alp-gmm, random_ratio: 0.1}
report:
  baseline: ALP-GMM
