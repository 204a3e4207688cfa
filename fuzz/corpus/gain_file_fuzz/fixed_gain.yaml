format: beliefbench-sbm-gain
version: 1
state_dim: 2
obs_dim: 1
eta: 0.5
gain:
  - [0.5]
  - [0.25]
