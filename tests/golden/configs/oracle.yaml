# The oracle and the Box2D settings: the saved-config golden test (saved_config_golden_test.cpp).
name: oracle
env: {name: bipedal-walker, bodies: [walker, short-walker]}
sac: {hidden_sizes: [64, 32], batch_size: 100, precision: bf16}
budget: 100000
eval_every: 10000
pretest_at: 20000
classroom: {students: 2}
test: {students: 2, types: each}
report: {baseline: Oracle}
conditions:
  - {name: Oracle, teacher: oracle, oracle_threshold: 0.6}
  - {name: ADR, teacher: adr, adr_steps: [0.3, 0.5]}
