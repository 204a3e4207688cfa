# The soak: over 10^9 estimator steps of the two guaranteed set-membership filters that run in
# microseconds (sm-ellipsoid, sbm) under worst-case noise (every draw on the boundary of its
# bound, or on a corner of a box), on the linear scenarios and the pendulum. The claim under test
# is the guarantee itself: zero misses, and the largest normalised distance at most 1 (up to the
# containment check's tolerance). sm-sdp, ~2 ms a step, has its own smaller soak
# (suites/soak-sdp.yaml).
#
#   build/bin/beliefbench run suites/soak.yaml --out results/soak
#
# 9 scenario entries x 2 estimators x 55600 trials x 1000 steps = 1.0008 x 10^9 steps; about
# half an hour on two cores of the development machine (docs/results/soak.md has the measured
# figures and the exact command).
name: soak
description: 10^9 worst-case steps of sm-ellipsoid and sbm on the linear scenarios and the pendulum
seed: 20261224
trials: 55600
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
  - name: random-stable-4-ellipsoid
    type: random-stable
    params: {state_dim: 4, input_dim: 1, obs_dim: 2, spectral_radius: 0.95, seed: 1,
             noise_shape: ellipsoid}
    noise: boundary
  - name: scalar
    type: scalar
    noise: boundary
  - name: scalar
    type: scalar
    noise: vertex
  - name: pendulum
    type: pendulum
    noise: boundary
  - name: pendulum
    type: pendulum
    noise: vertex

estimators:
  - name: sm-ellipsoid
    type: sm-ellipsoid
  - name: sbm
    type: sbm
