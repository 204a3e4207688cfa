# sbfor c+ = KN4md
format: beliefbench-sbm-gain
version: 1
state_dim: 2
obs_dim: 2
eta: optimal
gain:
  - [0.3880102035, -1e-30]
  - [0.8179982166817, 6.02214076e+23]
training:
  generator: beliefch 0.1.0 fit-gain
  scenario: pœœœœœœœœœœœendulum
  scenario_params: {damping: 1, dt: 0.05}
  noise: uniform
  noise_params: {}
  missing_probability: 1
  trials: 20
  steps: 100
  seed: 1
  algorithm: LN_BOBYQAÿÿÿÿ
  max_evaluations: 400
  evaluations: 38
  initial_objective: 82242236547
  objective: 0.3789910752607796
  optimal_objective: 0.391211389249
