# Every committed PPO policy (docs/results/ppo/, trained by scripts/train-policies) evaluated on
# 100 episodes of the tasks it was trained for, beside the scripted random, greedy and oracle
# policies on the same episodes (common random numbers: every cell of a task sees the same noise),
# which give the scale of docs/results/ppo.md: score = (return - random) / (oracle - random).
# Run from the repository root (the policy paths are relative to it):
#
#   build/bin/beliefbench run suites/policies.yaml [--out DIR] [--threads N]
#   scripts/ppo-tables results/policies/summary.csv
#
# The policies act on their Gaussian's mean (deterministic). safe-nav's policies run with and
# without the belief-set shield, under the noise they were trained with (uniform) and under the
# adversarial boundary noise. A ctest runs this file with one episode per cell.
name: policies
description: PPO policies trained on each estimator's belief, against scripted policies
seed: 20261225
trials: 100                    # evaluation episodes per cell

tasks:
  - {name: hike, type: mountain-hike, noise: uniform}
  - {name: hike-flicker, type: mountain-hike, params: {flicker: 0.5}, noise: uniform}
  - {name: safe-nav, type: safe-nav, noise: uniform}
  - {name: safe-nav, type: safe-nav, noise: boundary}

estimators:
  - type: sm-ellipsoid
  - type: sbm
  - type: pf
  - type: ukf
  - type: none                 # the raw observation, labelled "observation"

policies:
  - {type: random, tasks: [hike, hike-flicker]}
  - {type: greedy, tasks: [hike, hike-flicker]}
  - {type: oracle, tasks: [hike, hike-flicker]}
  - {type: random, tasks: [safe-nav], estimators: [sm-ellipsoid, pf, ukf]}
  - {type: greedy, tasks: [safe-nav], estimators: [sm-ellipsoid, pf, ukf]}
  - {type: oracle, tasks: [safe-nav], estimators: [sm-ellipsoid, pf, ukf]}
  - {type: greedy, shield: true, tasks: [safe-nav], estimators: [sm-ellipsoid, pf, ukf]}
  # mountain-hike: PPO behind each belief and on the raw observation, 5 seeds
  - {name: ppo-s1, type: file, params: {path: docs/results/ppo/mountain-hike/sm-ellipsoid-seed1.json}, tasks: [hike], estimators: [sm-ellipsoid]}
  - {name: ppo-s2, type: file, params: {path: docs/results/ppo/mountain-hike/sm-ellipsoid-seed2.json}, tasks: [hike], estimators: [sm-ellipsoid]}
  - {name: ppo-s3, type: file, params: {path: docs/results/ppo/mountain-hike/sm-ellipsoid-seed3.json}, tasks: [hike], estimators: [sm-ellipsoid]}
  - {name: ppo-s4, type: file, params: {path: docs/results/ppo/mountain-hike/sm-ellipsoid-seed4.json}, tasks: [hike], estimators: [sm-ellipsoid]}
  - {name: ppo-s5, type: file, params: {path: docs/results/ppo/mountain-hike/sm-ellipsoid-seed5.json}, tasks: [hike], estimators: [sm-ellipsoid]}
  - {name: ppo-s1, type: file, params: {path: docs/results/ppo/mountain-hike/sbm-seed1.json}, tasks: [hike], estimators: [sbm]}
  - {name: ppo-s2, type: file, params: {path: docs/results/ppo/mountain-hike/sbm-seed2.json}, tasks: [hike], estimators: [sbm]}
  - {name: ppo-s3, type: file, params: {path: docs/results/ppo/mountain-hike/sbm-seed3.json}, tasks: [hike], estimators: [sbm]}
  - {name: ppo-s4, type: file, params: {path: docs/results/ppo/mountain-hike/sbm-seed4.json}, tasks: [hike], estimators: [sbm]}
  - {name: ppo-s5, type: file, params: {path: docs/results/ppo/mountain-hike/sbm-seed5.json}, tasks: [hike], estimators: [sbm]}
  - {name: ppo-s1, type: file, params: {path: docs/results/ppo/mountain-hike/pf-seed1.json}, tasks: [hike], estimators: [pf]}
  - {name: ppo-s2, type: file, params: {path: docs/results/ppo/mountain-hike/pf-seed2.json}, tasks: [hike], estimators: [pf]}
  - {name: ppo-s3, type: file, params: {path: docs/results/ppo/mountain-hike/pf-seed3.json}, tasks: [hike], estimators: [pf]}
  - {name: ppo-s4, type: file, params: {path: docs/results/ppo/mountain-hike/pf-seed4.json}, tasks: [hike], estimators: [pf]}
  - {name: ppo-s5, type: file, params: {path: docs/results/ppo/mountain-hike/pf-seed5.json}, tasks: [hike], estimators: [pf]}
  - {name: ppo-s1, type: file, params: {path: docs/results/ppo/mountain-hike/ukf-seed1.json}, tasks: [hike], estimators: [ukf]}
  - {name: ppo-s2, type: file, params: {path: docs/results/ppo/mountain-hike/ukf-seed2.json}, tasks: [hike], estimators: [ukf]}
  - {name: ppo-s3, type: file, params: {path: docs/results/ppo/mountain-hike/ukf-seed3.json}, tasks: [hike], estimators: [ukf]}
  - {name: ppo-s4, type: file, params: {path: docs/results/ppo/mountain-hike/ukf-seed4.json}, tasks: [hike], estimators: [ukf]}
  - {name: ppo-s5, type: file, params: {path: docs/results/ppo/mountain-hike/ukf-seed5.json}, tasks: [hike], estimators: [ukf]}
  - {name: ppo-s1, type: file, params: {path: docs/results/ppo/mountain-hike/observation-seed1.json}, tasks: [hike], estimators: [observation]}
  - {name: ppo-s2, type: file, params: {path: docs/results/ppo/mountain-hike/observation-seed2.json}, tasks: [hike], estimators: [observation]}
  - {name: ppo-s3, type: file, params: {path: docs/results/ppo/mountain-hike/observation-seed3.json}, tasks: [hike], estimators: [observation]}
  - {name: ppo-s4, type: file, params: {path: docs/results/ppo/mountain-hike/observation-seed4.json}, tasks: [hike], estimators: [observation]}
  - {name: ppo-s5, type: file, params: {path: docs/results/ppo/mountain-hike/observation-seed5.json}, tasks: [hike], estimators: [observation]}
  # mountain-hike-flicker: PPO behind each belief and on the raw observation, 5 seeds
  - {name: ppo-s1, type: file, params: {path: docs/results/ppo/mountain-hike-flicker/sm-ellipsoid-seed1.json}, tasks: [hike-flicker], estimators: [sm-ellipsoid]}
  - {name: ppo-s2, type: file, params: {path: docs/results/ppo/mountain-hike-flicker/sm-ellipsoid-seed2.json}, tasks: [hike-flicker], estimators: [sm-ellipsoid]}
  - {name: ppo-s3, type: file, params: {path: docs/results/ppo/mountain-hike-flicker/sm-ellipsoid-seed3.json}, tasks: [hike-flicker], estimators: [sm-ellipsoid]}
  - {name: ppo-s4, type: file, params: {path: docs/results/ppo/mountain-hike-flicker/sm-ellipsoid-seed4.json}, tasks: [hike-flicker], estimators: [sm-ellipsoid]}
  - {name: ppo-s5, type: file, params: {path: docs/results/ppo/mountain-hike-flicker/sm-ellipsoid-seed5.json}, tasks: [hike-flicker], estimators: [sm-ellipsoid]}
  - {name: ppo-s1, type: file, params: {path: docs/results/ppo/mountain-hike-flicker/sbm-seed1.json}, tasks: [hike-flicker], estimators: [sbm]}
  - {name: ppo-s2, type: file, params: {path: docs/results/ppo/mountain-hike-flicker/sbm-seed2.json}, tasks: [hike-flicker], estimators: [sbm]}
  - {name: ppo-s3, type: file, params: {path: docs/results/ppo/mountain-hike-flicker/sbm-seed3.json}, tasks: [hike-flicker], estimators: [sbm]}
  - {name: ppo-s4, type: file, params: {path: docs/results/ppo/mountain-hike-flicker/sbm-seed4.json}, tasks: [hike-flicker], estimators: [sbm]}
  - {name: ppo-s5, type: file, params: {path: docs/results/ppo/mountain-hike-flicker/sbm-seed5.json}, tasks: [hike-flicker], estimators: [sbm]}
  - {name: ppo-s1, type: file, params: {path: docs/results/ppo/mountain-hike-flicker/pf-seed1.json}, tasks: [hike-flicker], estimators: [pf]}
  - {name: ppo-s2, type: file, params: {path: docs/results/ppo/mountain-hike-flicker/pf-seed2.json}, tasks: [hike-flicker], estimators: [pf]}
  - {name: ppo-s3, type: file, params: {path: docs/results/ppo/mountain-hike-flicker/pf-seed3.json}, tasks: [hike-flicker], estimators: [pf]}
  - {name: ppo-s4, type: file, params: {path: docs/results/ppo/mountain-hike-flicker/pf-seed4.json}, tasks: [hike-flicker], estimators: [pf]}
  - {name: ppo-s5, type: file, params: {path: docs/results/ppo/mountain-hike-flicker/pf-seed5.json}, tasks: [hike-flicker], estimators: [pf]}
  - {name: ppo-s1, type: file, params: {path: docs/results/ppo/mountain-hike-flicker/ukf-seed1.json}, tasks: [hike-flicker], estimators: [ukf]}
  - {name: ppo-s2, type: file, params: {path: docs/results/ppo/mountain-hike-flicker/ukf-seed2.json}, tasks: [hike-flicker], estimators: [ukf]}
  - {name: ppo-s3, type: file, params: {path: docs/results/ppo/mountain-hike-flicker/ukf-seed3.json}, tasks: [hike-flicker], estimators: [ukf]}
  - {name: ppo-s4, type: file, params: {path: docs/results/ppo/mountain-hike-flicker/ukf-seed4.json}, tasks: [hike-flicker], estimators: [ukf]}
  - {name: ppo-s5, type: file, params: {path: docs/results/ppo/mountain-hike-flicker/ukf-seed5.json}, tasks: [hike-flicker], estimators: [ukf]}
  - {name: ppo-s1, type: file, params: {path: docs/results/ppo/mountain-hike-flicker/observation-seed1.json}, tasks: [hike-flicker], estimators: [observation]}
  - {name: ppo-s2, type: file, params: {path: docs/results/ppo/mountain-hike-flicker/observation-seed2.json}, tasks: [hike-flicker], estimators: [observation]}
  - {name: ppo-s3, type: file, params: {path: docs/results/ppo/mountain-hike-flicker/observation-seed3.json}, tasks: [hike-flicker], estimators: [observation]}
  - {name: ppo-s4, type: file, params: {path: docs/results/ppo/mountain-hike-flicker/observation-seed4.json}, tasks: [hike-flicker], estimators: [observation]}
  - {name: ppo-s5, type: file, params: {path: docs/results/ppo/mountain-hike-flicker/observation-seed5.json}, tasks: [hike-flicker], estimators: [observation]}
  # safe-nav: PPO behind sm-ellipsoid, pf and ukf, without and with the shield, 5 seeds
  - {name: ppo-s1, type: file, params: {path: docs/results/ppo/safe-nav/sm-ellipsoid-seed1.json}, tasks: [safe-nav], estimators: [sm-ellipsoid]}
  - {name: ppo-s1+shield, type: file, params: {path: docs/results/ppo/safe-nav/sm-ellipsoid-seed1.json}, shield: true, tasks: [safe-nav], estimators: [sm-ellipsoid]}
  - {name: ppo-s2, type: file, params: {path: docs/results/ppo/safe-nav/sm-ellipsoid-seed2.json}, tasks: [safe-nav], estimators: [sm-ellipsoid]}
  - {name: ppo-s2+shield, type: file, params: {path: docs/results/ppo/safe-nav/sm-ellipsoid-seed2.json}, shield: true, tasks: [safe-nav], estimators: [sm-ellipsoid]}
  - {name: ppo-s3, type: file, params: {path: docs/results/ppo/safe-nav/sm-ellipsoid-seed3.json}, tasks: [safe-nav], estimators: [sm-ellipsoid]}
  - {name: ppo-s3+shield, type: file, params: {path: docs/results/ppo/safe-nav/sm-ellipsoid-seed3.json}, shield: true, tasks: [safe-nav], estimators: [sm-ellipsoid]}
  - {name: ppo-s4, type: file, params: {path: docs/results/ppo/safe-nav/sm-ellipsoid-seed4.json}, tasks: [safe-nav], estimators: [sm-ellipsoid]}
  - {name: ppo-s4+shield, type: file, params: {path: docs/results/ppo/safe-nav/sm-ellipsoid-seed4.json}, shield: true, tasks: [safe-nav], estimators: [sm-ellipsoid]}
  - {name: ppo-s5, type: file, params: {path: docs/results/ppo/safe-nav/sm-ellipsoid-seed5.json}, tasks: [safe-nav], estimators: [sm-ellipsoid]}
  - {name: ppo-s5+shield, type: file, params: {path: docs/results/ppo/safe-nav/sm-ellipsoid-seed5.json}, shield: true, tasks: [safe-nav], estimators: [sm-ellipsoid]}
  - {name: ppo-s1, type: file, params: {path: docs/results/ppo/safe-nav/pf-seed1.json}, tasks: [safe-nav], estimators: [pf]}
  - {name: ppo-s1+shield, type: file, params: {path: docs/results/ppo/safe-nav/pf-seed1.json}, shield: true, tasks: [safe-nav], estimators: [pf]}
  - {name: ppo-s2, type: file, params: {path: docs/results/ppo/safe-nav/pf-seed2.json}, tasks: [safe-nav], estimators: [pf]}
  - {name: ppo-s2+shield, type: file, params: {path: docs/results/ppo/safe-nav/pf-seed2.json}, shield: true, tasks: [safe-nav], estimators: [pf]}
  - {name: ppo-s3, type: file, params: {path: docs/results/ppo/safe-nav/pf-seed3.json}, tasks: [safe-nav], estimators: [pf]}
  - {name: ppo-s3+shield, type: file, params: {path: docs/results/ppo/safe-nav/pf-seed3.json}, shield: true, tasks: [safe-nav], estimators: [pf]}
  - {name: ppo-s4, type: file, params: {path: docs/results/ppo/safe-nav/pf-seed4.json}, tasks: [safe-nav], estimators: [pf]}
  - {name: ppo-s4+shield, type: file, params: {path: docs/results/ppo/safe-nav/pf-seed4.json}, shield: true, tasks: [safe-nav], estimators: [pf]}
  - {name: ppo-s5, type: file, params: {path: docs/results/ppo/safe-nav/pf-seed5.json}, tasks: [safe-nav], estimators: [pf]}
  - {name: ppo-s5+shield, type: file, params: {path: docs/results/ppo/safe-nav/pf-seed5.json}, shield: true, tasks: [safe-nav], estimators: [pf]}
  - {name: ppo-s1, type: file, params: {path: docs/results/ppo/safe-nav/ukf-seed1.json}, tasks: [safe-nav], estimators: [ukf]}
  - {name: ppo-s1+shield, type: file, params: {path: docs/results/ppo/safe-nav/ukf-seed1.json}, shield: true, tasks: [safe-nav], estimators: [ukf]}
  - {name: ppo-s2, type: file, params: {path: docs/results/ppo/safe-nav/ukf-seed2.json}, tasks: [safe-nav], estimators: [ukf]}
  - {name: ppo-s2+shield, type: file, params: {path: docs/results/ppo/safe-nav/ukf-seed2.json}, shield: true, tasks: [safe-nav], estimators: [ukf]}
  - {name: ppo-s3, type: file, params: {path: docs/results/ppo/safe-nav/ukf-seed3.json}, tasks: [safe-nav], estimators: [ukf]}
  - {name: ppo-s3+shield, type: file, params: {path: docs/results/ppo/safe-nav/ukf-seed3.json}, shield: true, tasks: [safe-nav], estimators: [ukf]}
  - {name: ppo-s4, type: file, params: {path: docs/results/ppo/safe-nav/ukf-seed4.json}, tasks: [safe-nav], estimators: [ukf]}
  - {name: ppo-s4+shield, type: file, params: {path: docs/results/ppo/safe-nav/ukf-seed4.json}, shield: true, tasks: [safe-nav], estimators: [ukf]}
  - {name: ppo-s5, type: file, params: {path: docs/results/ppo/safe-nav/ukf-seed5.json}, tasks: [safe-nav], estimators: [ukf]}
  - {name: ppo-s5+shield, type: file, params: {path: docs/results/ppo/safe-nav/ukf-seed5.json}, shield: true, tasks: [safe-nav], estimators: [ukf]}
