# The most accurate measured simulator physics (sim_backend/README.md): 1/200 s steps, 50 iterations, K = 100 1/s.
# About 25 % slower than the default 1/100 s; yaw drift while walking straight 0.05 instead of 0.4-0.8 deg/s.
backend:
  pybullet:
    substeps: 2
    solver_iterations: 50
    motor_gain_per_s: 100.0
