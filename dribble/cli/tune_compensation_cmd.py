"""`dribble tune-compensation`: tune a calibration's FLC gain adjustment in the simulator playing it
(calibration/fit/tune.py)."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from dribble.cli.common import add_executor_arguments, add_json_argument, executor_from_args, print_json
from dribble.core.errors import DribbleError


def _gains(text: str) -> tuple[float, ...]:
    try:
        return tuple(float(x) for x in text.split(",") if x.strip())
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated numbers, got {text!r}") from None


def register(sub) -> None:
    from calibration.fit.tune import DEFAULT_GAINS
    p = sub.add_parser("tune-compensation", help="tune a calibration's FLC gain adjustment in the simulator",
                       description="The simulator plays the calibration (fitted by `dribble calibrate`), the "
                                   "behaviour compensates it, and each FLC gain scale of the grid (vy and "
                                   "vtheta together) is run on the scenes; the one with the shortest mean "
                                   "dribbling time is written into a copy of the calibration with every "
                                   "candidate's figure in its provenance. Finished runs are kept in --out; call "
                                   "again to resume.")
    p.add_argument("--calibration", required=True, metavar="YAML", help="calibration file to tune")
    p.add_argument("-o", "--output", type=Path, required=True, metavar="YAML", help="tuned calibration to write")
    p.add_argument("--gains", type=_gains, default=DEFAULT_GAINS,
                   help="comma-separated FLC gain scales to try (default "
                        f"{','.join(f'{g:g}' for g in DEFAULT_GAINS)})")
    p.add_argument("--scenes", default="1,2,3", help="comma-separated scenes (default 1,2,3)")
    p.add_argument("--runs", type=int, default=10, help="runs per scene and candidate (default 10)")
    p.add_argument("--seed", type=int, default=7,
                   help="seed block: run i uses noise seed SEED*1000+i (default 7: not the validation seeds)")
    p.add_argument("--failure-penalty-s", type=float, default=60.0, help="added to the time of a failed run")
    p.add_argument("--out", type=Path, metavar="DIR", help="run folder (default runs/tune_compensation/<output>)")
    add_executor_arguments(p, os.cpu_count() or 1)
    add_json_argument(p)
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    from calibration.fit.tune import TuneSpec, tune, write_tuned_calibration
    if args.output.suffix not in (".yaml", ".yml"):
        raise DribbleError(f"-o {args.output}: expected a .yaml file")
    out = args.out or Path("runs") / "tune_compensation" / args.output.stem
    spec = TuneSpec(calibration=args.calibration, gains=tuple(args.gains),
                    scenes=tuple(s.strip() for s in args.scenes.split(",") if s.strip()), runs=args.runs,
                    seed=args.seed, out=str(out), failure_penalty_s=args.failure_penalty_s)
    try:
        with executor_from_args(args, progress=not args.json) as executor:
            result = tune(spec, executor, progress=not args.json)
    except KeyboardInterrupt:
        print(f"dribble tune-compensation: interrupted; finished runs are kept in {out} (call again, with either "
              "executor, to resume)", file=sys.stderr)
        return 130
    path = write_tuned_calibration(spec, result, args.output)
    if args.json:
        print_json({"output": str(path), "out": str(out), **result})
    else:
        print(f"wrote {path}: FLC gain scale {result['best_gain']:g}")
        for c in result["candidates"]:
            print(f"  gain {c['gain']:5g}: mean dribbling time {c['objective_s']:7.2f} s, "
                  f"{c['failures']} failed of {c['runs']}")
    return 0
