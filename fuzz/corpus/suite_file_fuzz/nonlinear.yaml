# Estimators that accept nonlinear models on the pendulum (angle measured: nonlinear dynamics;
# horizontal position measured: nonlinear observation too) and the Van der Pol oscillator, on the
# same simulated data (common random numbers).
#
#   build/bin/beliefbench run suites/nonlinear.yaml [--out DIR] [--threads N]
name: nonlinear
description: set-membership vs EKF, UKF and particle filter on pendulum and van-der-pol
seed: 20240501
trials: 100
steps: 100

scenarios:
  - name: pendulum
    type: pendulum
    noise: uniform
  - name: pendulum
    type: pendulum
    noise: boundary
  - name: pendulum-horizontal
    type: pendulum
    params: {measurement: horizontal}
    noise: boundary
  - name: van-der-pol
    type: van-der-pol
    noise: uniform
  - name: van-der-pol
    type: van-der-pol
    noise: boundary

estimators:
  - name: sm-ellipsoid           # extended set-membership: guaranteed on nonlinear models too
    type: sm-ellipsoid
  - name: sbm
    type: sbm
  - name: ekf
    type: ekf
  - name: ukf
    type: ukf
  - name: pf
    type: pf
