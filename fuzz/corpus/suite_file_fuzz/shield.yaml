# The shield's zero-violation claim: greedy behind the belief-set safety shield on safe-nav, on a
# guaranteed estimator (sm-ellipsoid) against two confidence-set estimators (kf, pf), under the
# two noise draws that sit on the declared bound (boundary, vertex), 1000 episodes each. The
# unshielded greedy beside it gives the return the shield costs.
#
#   build/bin/beliefbench run suites/shield.yaml [--out DIR] [--threads N]
name: shield
description: greedy with and without the safety shield on safe-nav, sm-ellipsoid vs kf and pf
seed: 20261224
trials: 1000                   # episodes per cell

tasks:
  - {name: safe-nav, type: safe-nav, noise: boundary}
  - {name: safe-nav, type: safe-nav, noise: vertex}

estimators:
  - type: sm-ellipsoid
  - type: kf
  - type: pf

policies:
  - type: greedy
  - type: greedy
    shield: true
