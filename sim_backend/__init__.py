"""The pybullet NAO simulator: world, robot model, HAL backend, simulated perception, episodes and walk trials.

Only `sim_backend.pb` imports pybullet (lazily, with its C banner kept off stdout); everything else gets the module
from `sim_backend.pb.pybullet()`. Nothing in `motion`, `hal` or `behaviour` imports this package: the simulator is
chosen by name through the HAL registry (`pybullet` → `sim_backend.backend:PybulletBackend`).
"""
