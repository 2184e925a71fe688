"""Hardware abstraction layer: the backend contract, the backend registry and the joint-limit boundary.

Backends (in-memory, pybullet simulator, LoLA socket, CAN bus) all implement `hal.backend.Backend`; they are
opened by name through `hal.registry.open_backend`, which imports a backend's module only when it is chosen.
"""
