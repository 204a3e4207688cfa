# The suite docs/scaling.md times with 1 and 2 MPI ranks (bench/mpi-scaling): the soak's two
# guaranteed filters on two of its scenarios, worst-case noise. 2 entries x 2 estimators x 2000
# trials x 1000 steps = 8 x 10^6 estimator steps.
name: scaling
description: MPI scaling of the Monte Carlo loop (sm-ellipsoid and sbm, 8e6 steps)
seed: 20261224
trials: 2000
steps: 1000
scenarios:
  - name: constant-velocity
    type: constant-velocity
    noise: vertex
    missing_probability: 0.1
  - name: random-stable-4
    type: random-stable
    params: {state_dim: 4, input_dim: 1, obs_dim: 2, spectral_radius: 0.95, seed: 1}
    noise: boundary
estimators:
  - type: sm-ellipsoid
  - type: sbm
