"""Benchmarks run by `dribble bench NAME`.

Each benchmark module provides `add_arguments(parser)` and `run(args) -> dict` (the figures; printed as exactly one
JSON object with --json). Modules are imported only when their benchmark is chosen.
"""

BENCHMARKS: dict[str, tuple[str, str]] = {
    # name: (module, one-line description)
    "loop": ("dribble.bench.loop", "framework overhead per motion frame (loop, buffers, watchdog, timing)"),
}
