# The default suite: the guaranteed ellipsoidal set-membership filter against a Kalman filter
# whose 99 % chi-square ellipsoid is read as a set, on the same simulated data (common random
# numbers), under noise that stays inside the declared bounds but is drawn in different ways.
#
#   build/bin/beliefbench run suites/default.yaml [--out DIR] [--threads N]
#
# Schema: see bb/suites/suite_file.h and docs/file-formats.md; `beliefbench list` shows every
# scenario, noise generator and estimator with its parameters. Unknown keys are errors.
name: default
description: sm-ellipsoid vs kf on constant-velocity and random-stable (n = 4) under bounded noise
seed: 20240501
trials: 500
steps: 200
record_steps: 10   # the steps of trials 0-9 of every cell go into results.sqlite's step table

scenarios:
  # 2-D point, state [px, py, vx, vy], position measured; box bounds.
  - name: constant-velocity
    type: constant-velocity
    noise: uniform             # uniform in the bound boxes
    missing_probability: 0.1   # one observation in ten is dropped
  - name: constant-velocity
    type: constant-velocity
    noise: boundary            # on the boundary of the bounds: the worst case for soundness
    missing_probability: 0.1
  - name: constant-velocity
    type: constant-velocity
    noise: vertex              # box corners only
    missing_probability: 0.1
  - name: constant-velocity
    type: constant-velocity
    noise: {type: truncated-gaussian, params: {sigma: 0.5}}
    missing_probability: 0.1

  # A random stable system, n = 4 states, 1 input, 2 outputs, spectral radius 0.95.
  - name: random-stable-4
    type: random-stable
    params: {state_dim: 4, input_dim: 1, obs_dim: 2, spectral_radius: 0.95, seed: 1}
    noise: uniform
  - name: random-stable-4
    type: random-stable
    params: {state_dim: 4, input_dim: 1, obs_dim: 2, spectral_radius: 0.95, seed: 1}
    noise: boundary
  - name: random-stable-4
    type: random-stable
    params: {state_dim: 4, input_dim: 1, obs_dim: 2, spectral_radius: 0.95, seed: 1}
    noise: {type: truncated-gaussian, params: {sigma: 0.5}}

estimators:
  - name: sm-ellipsoid         # guaranteed: must never miss
    type: sm-ellipsoid
  - name: kf                   # confidence set at level 0.99 under its own Gaussian model
    type: kf
    params: {confidence: 0.99}
