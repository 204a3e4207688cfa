# The soak of sm-sdp, the optimal joint prediction-and-update SDP: ~2 ms a step (one SDPA solve,
# serialised), so 10^5 worst-case steps rather than suites/soak.yaml's 10^9, on the linear
# scenarios it accepts (its SDP is for linear models).
#
#   build/bin/beliefbench run suites/soak-sdp.yaml --out results/soak-sdp
#
# 4 scenario entries x 25 trials x 1000 steps = 10^5 steps (docs/results/soak.md).
name: soak-sdp
description: 10^5 worst-case steps of sm-sdp on constant-velocity and random-stable-4
seed: 20261224
trials: 25
steps: 1000

scenarios:
  - name: constant-velocity
    type: constant-velocity
    noise: boundary
    missing_probability: 0.1
  - name: constant-velocity
    type: constant-velocity
    noise: vertex
    missing_probability: 0.1
  - name: random-stable-4
    type: random-stable
    params: {state_dim: 4, input_dim: 1, obs_dim: 2, spectral_radius: 0.95, seed: 1}
    noise: boundary
  - name: random-stable-4
    type: random-stable
    params: {state_dim: 4, input_dim: 1, obs_dim: 2, spectral_radius: 0.95, seed: 1}
    noise: vertex

estimators:
  - name: sm-sdp
    type: sm-sdp
