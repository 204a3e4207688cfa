# A cart on a rail, sampled every dt = 0.1 s: state x = [position (m), velocity (m/s)], input
# u = the commanded acceleration (m/s^2), measurement y = the position.
#   x_{t+1} = A x_t + B u_t + w_t,   y_t = C x_t + v_t
# The unknown part of the acceleration is at most 0.1 m/s^2, which moves the position by at most
# 0.1 dt^2 / 2 = 0.0005 m and the velocity by at most 0.1 dt = 0.01 m/s per step; the position
# sensor is off by at most 0.05 m. Nothing is assumed about how the errors are distributed.
A: [[1, 0.1],
    [0, 1]]
B: [[0.005],
    [0.1]]
C: [[1, 0]]
process_noise: {box: [0.0005, 0.01]}
observation_noise: {box: [0.05]}
# The cart starts within 0.5 m of the origin at a speed of at most 0.2 m/s.
initial_set: {center: [0, 0], box: [0.5, 0.2]}
