"""Options shared by the subcommands (configuration overlays, JSON output)."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from dribble.robot.configuration import DEFAULT, LoadedSettings, load_settings


def add_config_arguments(parser: argparse.ArgumentParser) -> None:
    g = parser.add_argument_group("configuration")
    g.add_argument("--robot", default=DEFAULT, metavar="NAME",
                   help="robot overlay calibration/robots/NAME.yaml (its calibration and overrides)")
    g.add_argument("--location", default=DEFAULT, metavar="NAME",
                   help="location overlay dribble/conf/locations/NAME.yaml (e.g. spl_9x6: the SPL field)")
    g.add_argument("--scenario", default=DEFAULT, metavar="NAME",
                   help="scenario overlay dribble/conf/scenarios/NAME.yaml")
    g.add_argument("--config", action="append", default=[], metavar="FILE",
                   help="extra overlay on top of everything (repeatable; the last one wins)")


def load_from_args(args: argparse.Namespace) -> LoadedSettings:
    return load_settings(robot=args.robot, location=args.location, scenario=args.scenario, extra=args.config)


def add_json_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", action="store_true", help="print exactly one JSON object on stdout")


def print_json(obj: Any) -> None:
    sys.stdout.write(json.dumps(obj, sort_keys=True, allow_nan=False) + "\n")
    sys.stdout.flush()


def add_executor_arguments(parser: argparse.ArgumentParser, workers_default: int,
                           workers_help: str = "worker processes (local executor) or CPUs of the local Ray") -> None:
    g = parser.add_argument_group("executor (where the runs go; the result files are the same on every executor)")
    g.add_argument("--workers", type=int, default=workers_default,
                   help=f"{workers_help} (default {workers_default})")
    g.add_argument("--executor", choices=("local", "ray"), default="local",
                   help="local: worker processes of this machine (default); ray: each unit of work is a Ray task "
                        "(pip install 'nao-dribble[cluster]')")
    g.add_argument("--ray-address", metavar="HOST:PORT",
                   help="join the Ray cluster whose head is at HOST:PORT (default with --executor ray: start a Ray "
                        "of --workers CPUs on this machine, loopback only, for this command)")
    g.add_argument("--retries", type=int, default=2, metavar="N",
                   help="run a failing unit (an exception, or its worker died) again up to N times (default 2); "
                        "errors of the input are not retried")


def executor_from_args(args: argparse.Namespace, progress: bool = True):
    """The executor of `add_executor_arguments` (not started yet: a Ray starts with the first map)."""
    from dribble.core.errors import DribbleError
    from dribble.offline.executor import RetryPolicy, make_executor
    if args.workers < 1:
        raise DribbleError(f"--workers must be at least 1, got {args.workers}")
    if args.retries < 0:
        raise DribbleError(f"--retries must be >= 0, got {args.retries}")
    if args.ray_address is not None and args.executor != "ray":
        raise DribbleError("--ray-address is only for --executor ray")
    if args.executor == "ray":
        from dribble.offline.executor.ray_backend import check_ray_installed
        check_ray_installed()   # one clear error now, before any work
    return make_executor(args.executor, args.workers, address=args.ray_address,
                         policy=RetryPolicy(retries=args.retries, no_retry=(DribbleError,)), progress=progress)


def executor_argv(args: argparse.Namespace) -> list[str]:
    """--executor, --retries and --ray-address of `args` as command-line words (to pass them on to a sweep command;
    --workers apart)."""
    out = ["--executor", args.executor, "--retries", str(args.retries)]
    if args.ray_address is not None:
        out += ["--ray-address", args.ray_address]
    return out


def result_command(argv: list[str]) -> str:
    """`dribble ARGV` for a result file: shell-quoted, without the executor options (they never change a result)."""
    import shlex

    from dribble.offline.executor import without_executor_options
    return "dribble " + " ".join(shlex.quote(w) for w in without_executor_options(argv))
