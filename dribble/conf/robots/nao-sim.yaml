# The simulated NAO (the pybullet backend). Overrides only what differs from the defaults.
backend:
  memory:
    seed: 0
