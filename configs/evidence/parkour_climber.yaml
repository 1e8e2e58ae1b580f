# Issue 31, evidence 1b: one Parkour climber student (default arms, leg_s 1) trained by ALP-GMM
# (ρ_rnd 10 %, fit every 250 episodes after 250 random ones) with the paper's SAC settings
# (app. "Soft Actor-Critic students": (400, 300) networks, lr 1e-3, batch 1000, a gradient step
# every 10 env steps, α 0.005; fp32) for 7M env steps, scored every 500k steps by the % of the
# climbers' expert test set (the 15 × 15 grid over the whole task space) with return > 230.
# No classroom: the one run is test student 0 of the only condition. Started, resumed and
# reported by scripts/evidence (docs/drl_evidence.md); by hand:
#   build/metaacl run configs/evidence/parkour_climber.yaml --out results/evidence/parkour_climber
name: evidence_parkour_climber
seed: 1
env:
  name: parkour
  bodies: [climber]
  leg_scale: 1
budget: 7000000              # env steps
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
