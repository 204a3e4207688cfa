A:
  - [0.9, 0.2, 0]
  - [-0.1, 0.8, 1e-3]
  - [0, 0, 1]
C:
  - [1, 0, 0]
  - [0, 0, 1]
process_noise:
  ellipsoid: [[1e-4, 0, 0], [0, 1e-4, 0], [0, 0, 2.5e-5]]
observation_noise: {box: [0.1, 0.2]}
initial_set:
  center: [0, 0.5, -1]
  box: [1, 1, 0.25]
