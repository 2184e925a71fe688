"""`dribble results`: re-make every results file in results/ from the registry of targets
(dribble/offline/results/targets.py), resumably, each file stamped with the git revision, the commands and the
date; results/headline.json (the figures the CI slice check re-runs) and results/paper_comparison.md with them."""

from __future__ import annotations

import argparse
import os
import sys

from dribble.cli.common import (
    add_executor_arguments,
    add_json_argument,
    executor_argv,
    executor_from_args,
    print_json,
    result_command,
)
from dribble.core.errors import DribbleError


def register(sub) -> None:
    p = sub.add_parser("results", help="re-make every results file (resumable; --list, --only NAME)",
                       description=__doc__)
    p.add_argument("--list", action="store_true", help="list the targets, their expected run times and state, and "
                                                       "the results files no target makes")
    p.add_argument("--only", action="append", metavar="NAME",
                   help="make only these targets (repeatable or comma-separated; their dependencies are read from "
                        "results/ as published)")
    p.add_argument("--skip", action="append", metavar="NAME", help="leave these targets out (repeatable)")
    p.add_argument("--no-pybullet", action="store_true", help="only the targets that do not need pybullet")
    p.add_argument("--force", action="store_true", help="re-make targets already made at this revision")
    add_executor_arguments(p, os.cpu_count() or 1, "parallel processes per command (local executor) or CPUs of "
                                                   "each command's local Ray")
    add_json_argument(p)
    p.set_defaults(handler=run)


def _names(values) -> list[str]:
    return [n.strip() for v in values or () for n in v.split(",") if n.strip()]


def run(args: argparse.Namespace) -> int:
    from dribble.offline.results.campaign import listing, load_targets
    from dribble.offline.results.campaign import run as run_campaign
    executor_from_args(args)   # bad executor options: one clear error now (the sweeps get them passed on)
    targets = load_targets()
    if args.list:
        info = listing()
        if args.json:
            print_json(info)
            return 0
        print(f"results targets (code revision {info['revision']}); expected minutes on 2 cores with 2 workers:")
        for t in info["targets"]:
            print(f"  {t['name']:<40s} {t['minutes']:6.1f} min  {'pybullet' if t['pybullet'] else 'no pybullet':<11s} "
                  f"{t['state']}")
            print(f"      {t['doc']}")
            print(f"      outputs: {', '.join(t['outputs'])}" + (f"; after: {', '.join(t['depends'])}"
                                                                   if t["depends"] else ""))
        total = sum(t["minutes"] for t in info["targets"])
        print(f"  all: about {total:.0f} min")
        if info["not_made_by_any_target"]:
            print("results files no target makes (they can go stale): " + ", ".join(info["not_made_by_any_target"]))
        return 0
    names = _names(args.only) or list(targets)
    unknown = [n for n in names + _names(args.skip) if n not in targets]
    if unknown:
        raise DribbleError(f"unknown results target(s) {', '.join(unknown)} (known: {', '.join(targets)}; "
                           "see dribble results --list)")
    names = [n for n in names if n not in set(_names(args.skip))]
    if args.no_pybullet:
        names = [n for n in names if not targets[n].pybullet]
    import signal

    def terminate(signum, frame):   # SIGTERM (a batch system, kill PID) ends like Ctrl-C: finished work is kept
        raise KeyboardInterrupt
    signal.signal(signal.SIGTERM, terminate)
    invocation = result_command(sys.argv[1:]) if sys.argv[1:2] == ["results"] else "dribble results"
    try:
        report = run_campaign(names, args.workers, force=args.force, invocation=invocation,
                              executor=tuple(executor_argv(args)))
    except KeyboardInterrupt:
        print("dribble results: interrupted; finished targets and runs are kept (call again to resume)",
              file=sys.stderr)
        return 130
    if args.json:
        print_json({"made": report})
    else:
        for r in report:
            print(f"{r['target']}: {r['minutes']:.1f} min; {', '.join(r['published'])}")
    return 0
