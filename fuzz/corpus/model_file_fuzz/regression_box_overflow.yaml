A: [[1, 0], [0, 1]]
C: [[1, 0]]
process_noise: {box: [1e200, 0.01]}
observation_noise: {box: [0.05]}
initial_set: {center: [0, 0], box: [1e200, 1e200]}
