# The whole estimator family on linear scenarios (sm-sdp solves a linear-model SDP, so it runs
# here only): the three guaranteed set-membership filters against the Gaussian and particle
# filters, on the same simulated data (common random numbers).
#
#   build/bin/beliefbench run suites/family.yaml [--out DIR] [--threads N]
#
# sm-sdp costs ~2 ms per step (one SDPA solve, serialised), so this suite takes about a minute;
# suites/nonlinear.yaml runs the estimators that accept nonlinear models on pendulum and
# van-der-pol.
name: family
description: every estimator on constant-velocity and random-stable (n = 4), uniform and boundary noise
seed: 20240501
trials: 50
steps: 100

scenarios:
  - name: constant-velocity
    type: constant-velocity
    noise: uniform
  - name: constant-velocity
    type: constant-velocity
    noise: boundary              # the worst case for soundness
  - name: random-stable-4
    type: random-stable
    params: {state_dim: 4, input_dim: 1, obs_dim: 2, spectral_radius: 0.95, seed: 1}
    noise: uniform
  - name: random-stable-4
    type: random-stable
    params: {state_dim: 4, input_dim: 1, obs_dim: 2, spectral_radius: 0.95, seed: 1}
    noise: boundary

estimators:
  - name: sm-ellipsoid           # guaranteed: min-trace sums, optimal intersections
    type: sm-ellipsoid
  - name: sbm                    # guaranteed: the paper's gain-and-eta update, per-step optimal gain
    type: sbm
  - name: sm-sdp                 # guaranteed: the joint prediction-update SDP (null-space form)
    type: sm-sdp
  - name: kf                     # 99 % chi-square ellipsoids of Gaussian filters
    type: kf
  - name: ukf
    type: ukf
  - name: pf                     # 1000 particles, covariance ellipsoid at 0.99
    type: pf
