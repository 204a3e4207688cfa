# a 2-state model
A: [[1, 0.1], [0, 1]]
B: [[0], [0.1]]
C: [[1, 0]]
process_noise: {box: [0.01, 0.02]}
observation_noise:
  ellipsoid: [[0.04]]
initial_set: {center: [0, 1], shape: [[1, 0], [0, 2]]}
