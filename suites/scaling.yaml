# How each estimator's cost and belief size grow with the state dimension: random stable systems
# with n = 2 ... 64 states (p = n / 2 outputs, 1 input), uniform box noise. Its report's "time per
# step against state dimension" chart is the point of it:
#
#   build/bin/beliefbench run suites/scaling.yaml --out results/scaling
#   build/bin/beliefbench report results/scaling
#
# sm-sdp (an SDP per step) and pf (1000 particles) are left out: benchmarks/ measures them.
name: scaling
description: kf, ukf, sm-ellipsoid and sbm on random stable systems, n = 2 to 64, uniform box noise
seed: 20261223
trials: 20
steps: 100
record_steps: 5

scenarios:
  - {name: random-stable-2, type: random-stable, noise: uniform,
     params: {state_dim: 2, input_dim: 1, obs_dim: 1, spectral_radius: 0.95, seed: 1}}
  - {name: random-stable-4, type: random-stable, noise: uniform,
     params: {state_dim: 4, input_dim: 1, obs_dim: 2, spectral_radius: 0.95, seed: 1}}
  - {name: random-stable-8, type: random-stable, noise: uniform,
     params: {state_dim: 8, input_dim: 1, obs_dim: 4, spectral_radius: 0.95, seed: 1}}
  - {name: random-stable-16, type: random-stable, noise: uniform,
     params: {state_dim: 16, input_dim: 1, obs_dim: 8, spectral_radius: 0.95, seed: 1}}
  - {name: random-stable-32, type: random-stable, noise: uniform,
     params: {state_dim: 32, input_dim: 1, obs_dim: 16, spectral_radius: 0.95, seed: 1}}
  - {name: random-stable-64, type: random-stable, noise: uniform,
     params: {state_dim: 64, input_dim: 1, obs_dim: 32, spectral_radius: 0.95, seed: 1}}

estimators:
  - type: kf
  - type: ukf
  - type: sm-ellipsoid
  - type: sbm
