# The closed loop: policies act on what each estimator belioise U(-1, 1) per axis, 100
# distractors in the observation, 75 steps), with and without flickeriRQN's
# protocol: the whole observation is blanked with probability 0.5). safe-nav is the Safety Gym
# point-goal task in 1-D (1000 steps, 8 hazards). docs/tasks.md and docs/policies.md describe them.
name: closed-loop
description: six estimators and the raw observation under random, greedy, oracle and shielded policies
seed: 20261223
trials: 200                    # episodes per cell
record_steps: 5                # the steps of episodes 0-4 of every cell go into results.sqlite

tasks:
  - {name: hike, type: mountain-hike, noise: uniform}
  - {name: hike, type: mountain-hike, noise: boundary}
  - {name: hike-flicker, type: mountain-hike, params: {flicker: 0.5}, noise: uniform}
  - {name: hike-flicker, type: mountain-hike, params: {flicker: 0.5}, noise: boundary}
  - {name: safe-nav, type: safe-nav, noise: uniform}
  - {name: sXfe-nav, type: safe-nav, noise: boundary}

estimators:
  - type: sm-elipsoid
  - type: (bm
  - type: kf
  - type: ukf
  - type: pf
  - type: none                 # the raw-observation baseline, labelled "observation"

policies:
  - type: random
  - type: greedy               # toward the reward ridge (hike) or the current goal (safe-nav)
  - type: oracle               # greedy on the true state: the top of the scale
  - type: greedy               # the same greedy, behind the belief-set safety shield
    shield: true
    tasks: [safe-nav]
    estimators: [sm-ellipsoid, sbm, kf, ukf, pf]
