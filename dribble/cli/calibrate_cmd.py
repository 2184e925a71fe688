"""`dribble calibrate`: fit a robot calibration file from MCAP logs (calibration/fit/); `dribble calibrate record`
records a calibration log in the simulator, `dribble calibrate nominal-walk` measures the nominal walk's response."""

from __future__ import annotations

import argparse
import shlex
from pathlib import Path

from dribble.cli.common import add_config_arguments, add_json_argument, print_json
from dribble.core.errors import DribbleError


def _seeds(text: str) -> tuple[int, ...]:
    try:
        return tuple(int(x) for x in text.split(",") if x.strip())
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated integers, got {text!r}") from None


def register(sub) -> None:
    p = sub.add_parser("calibrate", help="fit a reality-gap calibration file from logs",
                       description="Fits what the logs identify: walk speed scale, bias and latency per axis "
                                   "(requested vs achieved speed from /sim/ground_truth), ball deceleration from "
                                   "free-rolling segments, ball percept noise and latency (percepts vs ground "
                                   "truth), with 95 %% intervals and residuals, and writes the calibration file "
                                   "with provenance. Values are relative to the nominal simulator: give logs of "
                                   "the nominal simulator doing the same with --baseline, or the nominal walk's "
                                   "measured response (calibration/fit/nominal_walk.yaml) is used. Fit parameters: "
                                   "calibration/fit/fit.yaml.")
    p.add_argument("--log", action="append", default=[], metavar="LOG",
                   help="MCAP log of the robot to calibrate (repeatable; required)")
    p.add_argument("--baseline", action="append", default=[], metavar="LOG",
                   help="MCAP log of the nominal simulator with the same excitation (repeatable)")
    p.add_argument("-o", "--output", type=Path, metavar="YAML", help="calibration file to write (required)")
    p.add_argument("--reference", default="calibration/sim/sim_default.yaml",
                   help="reference simulator calibration (noise model and latency the percept fit compares with)")
    p.add_argument("--nominal-walk", metavar="YAML",
                   help="measured nominal walk response (default: fit.yaml nominal_walk.file)")
    p.add_argument("--seed", type=int, default=0, help="bootstrap seed")
    add_json_argument(p)
    p.set_defaults(handler=run)
    csub = p.add_subparsers(dest="calibrate_command", metavar="SUBCOMMAND")

    r = csub.add_parser("record", help="record a calibration log: the simulator walks the excitation of fit.yaml",
                        description="The simulator (nominal, or playing --profile) walks the scripted speed steps "
                                    "of calibration/fit/fit.yaml `excitation` with the ball launched ahead of the "
                                    "robot, recording requests, ground truth and percepts to an MCAP log that "
                                    "`dribble calibrate` fits.")
    r.add_argument("--out", type=Path, required=True, metavar="LOG", help="MCAP log to write (never overwritten)")
    r.add_argument("--profile", default="sim",
                   help="sim (nominal simulator), robot-like, or a robot calibration / overlay FILE the simulator "
                        "plays (default sim)")
    r.add_argument("--seed", type=int, default=1, help="noise seed")
    r.add_argument("--duration-s", type=float, help="shorter than the excitation (default: its duration)")
    r.add_argument("--keep-existing", action="store_true",
                   help="an existing --out log is kept and nothing is recorded (resuming a series of recordings)")
    add_json_argument(r)
    add_config_arguments(r)
    r.set_defaults(handler=_record)

    n = csub.add_parser("nominal-walk", help="measure the nominal walk's response (calibration/fit/nominal_walk.yaml)",
                        description="Records the excitation of calibration/fit/fit.yaml in the nominal simulator "
                                    "(default settings) once per seed, fits the walk (gain, bias, lag per axis, "
                                    "95 %% bootstrap intervals) and writes the file `dribble calibrate` uses when "
                                    "it gets no --baseline logs, with its provenance and a digest of the settings "
                                    "it depends on. Logs are kept in --logs; a second call reuses them.")
    n.add_argument("--out", type=Path, required=True, metavar="YAML", help="file to write")
    n.add_argument("--seeds", type=_seeds, help="comma-separated noise seeds (default: fit.yaml nominal_walk.seeds)")
    n.add_argument("--logs", type=Path, metavar="DIR", help="log folder (default runs/nominal_walk/<digest>)")
    n.add_argument("--seed", type=int, default=0, help="bootstrap seed")
    add_json_argument(n)
    n.set_defaults(handler=_nominal_walk)


def run(args: argparse.Namespace) -> int:
    from calibration.fit.estimate import calibrate, write_calibration
    if not args.log:
        raise DribbleError("calibrate: give at least one --log (or a subcommand: record, nominal-walk)")
    if args.output is None:
        raise DribbleError("calibrate: -o/--output YAML is required")
    if args.output.suffix not in (".yaml", ".yml"):
        raise DribbleError(f"-o {args.output}: expected a .yaml file")
    result = calibrate([str(p) for p in args.log], [str(p) for p in args.baseline], args.reference, args.seed,
                       args.nominal_walk)
    out = write_calibration(result, args.output)
    if args.json:
        print_json({"output": str(out), **result})
    else:
        print(f"wrote {out} ({result['relative_to']})")
        for k, e in result["values"].items():
            print(f"  {k:28s} {e['value']:9.4g}  95% CI {e['ci95'][0]:.4g}..{e['ci95'][1]:.4g}  "
                  f"residual rms {e['residual_rms']:.3g}  (n={e['n']})")
        for k, why in result["not_identified"].items():
            print(f"  not identified: {k}: {why}")
    return 0


def _record(args: argparse.Namespace) -> int:
    from calibration.fit.excitation import record_excitation_log
    from dribble.offline.validation import resolve_profile
    if args.out.suffix != ".mcap":
        raise DribbleError(f"--out {args.out}: expected a .mcap file")
    if args.duration_s is not None and not args.duration_s > 0.0:
        raise DribbleError(f"--duration-s {args.duration_s:g}: must be positive")
    name, overlays = resolve_profile(args.profile)
    if args.keep_existing and args.out.is_file():
        if args.json:
            print_json({"output": str(args.out), "profile": name, "seed": args.seed, "kept": True})
        else:
            print(f"kept {args.out} (exists)")
        return 0
    path = record_excitation_log(args.out, tuple(args.config) + tuple(overlays), seed=args.seed, robot=args.robot,
                                 location=args.location, scenario=args.scenario, duration_s=args.duration_s)
    if args.json:
        print_json({"output": str(path), "profile": name, "seed": args.seed, "kept": False})
    else:
        print(f"wrote {path} (profile {name}, seed {args.seed})")
    return 0


def _nominal_walk(args: argparse.Namespace) -> int:
    from calibration.fit.nominal_walk import measure
    if args.out.suffix not in (".yaml", ".yml"):
        raise DribbleError(f"--out {args.out}: expected a .yaml file")
    argv = ["calibrate", "nominal-walk", "--out", str(args.out)]
    if args.seeds is not None:
        argv += ["--seeds", ",".join(str(s) for s in args.seeds)]
    if args.logs is not None:
        argv += ["--logs", str(args.logs)]
    if args.seed != 0:
        argv += ["--seed", str(args.seed)]
    command = "dribble " + " ".join(shlex.quote(a) for a in argv)
    out, data = measure(args.out, args.seeds, args.logs, command, args.seed, progress=not args.json)
    if args.json:
        print_json({"output": str(out), **data})
    else:
        print(f"wrote {out}")
        for axis in ("vx", "vy", "vtheta"):
            a = data[axis]
            print(f"  {axis:7s} gain {a['gain']:.4f} ({a['gain_ci95'][0]:.4f}..{a['gain_ci95'][1]:.4f})  lag "
                  f"{a['lag_ms']:.1f} ms ({a['lag_ci95_ms'][0]:.1f}..{a['lag_ci95_ms'][1]:.1f})  bias {a['bias']:.3g}")
    return 0
