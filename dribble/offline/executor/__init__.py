"""Executors for offline sweeps: `local` (worker processes of this machine) and `ray` (a Ray started here, or an
existing Ray cluster). The contract is in base.py; Ray is imported only by ray_backend.py, and only when a ray
executor starts (the `cluster` extra: the robot install never has Ray)."""

from .base import (
    EXECUTOR_OPTIONS,
    EXECUTORS,
    WORKER_ENV,
    Executor,
    ExecutorError,
    Failure,
    RetryPolicy,
    TaskFailed,
    without_executor_options,
)
from .factory import make_executor

__all__ = ["EXECUTOR_OPTIONS", "EXECUTORS", "WORKER_ENV", "Executor", "ExecutorError", "Failure", "RetryPolicy",
           "TaskFailed", "make_executor", "without_executor_options"]
