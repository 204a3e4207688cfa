A: [[1, 0], [0, 1]]
C: [[1, 0]]
process_noise: {ellipsoid: [[1e300, 1e300],[1e300, 1e300]]}
observation_noise: {box: [0.05]}
initial_set: {center: [0, 0], shape: [[1e308, -1e308], [-1e308, 1e308]]}
