"""The `dribble` command line.

Each subcommand lives in its own module providing `register(subparsers)`; the module's handler receives the parsed
arguments and returns an exit code. User errors (`DribbleError`) are printed as one line, never as a traceback.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import signal
import sys
import threading

from dribble.core.errors import DribbleError

# Modules that register subcommands, in --help order.
COMMAND_MODULES: tuple[str, ...] = (
    "dribble.cli.demo_cmd",
    "dribble.cli.config_cmd",
    "dribble.cli.bench_cmd",
    "dribble.cli.sim_cmd",
    "dribble.cli.log_cmd",
    "dribble.cli.tune_flc_cmd",
    "dribble.cli.train_cmd",
    "dribble.cli.validate_cmd",
    "dribble.cli.run_cmd",
    "dribble.cli.fake_lola_cmd",
    "dribble.cli.fake_gamecontroller_cmd",
    "dribble.cli.bundle_cmd",
    "dribble.cli.calibrate_cmd",
    "dribble.cli.tune_compensation_cmd",
    "dribble.cli.fuzz_cmd",
    "dribble.cli.results_cmd",
)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="dribble",
        description="NAO ball dribbling (Leottau et al., RoboCup 2014): behaviour, motion, simulator and tools.")
    parser.add_argument("-v", "--verbose", action="count", default=0, help="more log output on stderr")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for name in COMMAND_MODULES:
        importlib.import_module(name).register(sub)
    return parser


def _terminated(signum, frame) -> None:
    raise KeyboardInterrupt  # SIGTERM (systemd's stop) outside a run: the same clean exit as Ctrl-C


def main(argv: list[str] | None = None) -> int:
    """Run one command; exit codes: its own, 2 for a user error (one line), 130 when interrupted by SIGINT or SIGTERM
    (one line, also during the start-up imports; a running loop handles both itself and stops safely first), 0 when
    stdout was closed early."""
    previous = None
    if threading.current_thread() is threading.main_thread():
        previous = signal.signal(signal.SIGTERM, _terminated)
    try:
        return _main(argv)
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


def _main(argv: list[str] | None) -> int:
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
        logging.basicConfig(level=logging.WARNING - 10 * min(args.verbose, 2), stream=sys.stderr,
                            format="%(levelname)s %(name)s: %(message)s")
        return int(args.handler(args) or 0)
    except DribbleError as exc:
        print(f"dribble: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("dribble: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0


if __name__ == "__main__":
    sys.exit(main())
