# sbm gain K (state_dim x obs_dim) for c+ = c + K (y - C c); see docs/file-formats.md
format: beliefbench-sbm-gain
version: 1
state_dim: 2
obs_dim: 2
eta: optimal
gain:
  - [0.38216826420102035, -1e-300]
  - [0.8179982166966817, 6.02214076e+23]
training:
  generator: beliefbench 0.1.0 fit-gain
  scenario: pendulum
  scenario_params: {damping: 1, dt: 0.05}
  noise: uniform
  noise_params: {}
  missing_probability: 0
  trials: 20
  steps: 100
  seed: 1
  algorithm: LN_BOBYQA
  max_evaluations: 400
  evaluations: 38
  initial_objective: 0.38197682242236547
  objective: 0.37899140752607796
  optimal_objective: 0.3912113724689249
