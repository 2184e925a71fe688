"""`dribble validate`: the Table 5 analogue (N seeded runs per scene, sim or robot-like profile)."""

from __future__ import annotations

import argparse
import dataclasses
import os
import sys
from pathlib import Path

from dribble.cli.common import (
    add_config_arguments,
    add_executor_arguments,
    add_json_argument,
    executor_from_args,
    print_json,
    result_command,
)
from dribble.core.errors import DribbleError


def register(sub) -> None:
    p = sub.add_parser("validate", help="validate the dribbling behaviour on the paper's scenes (Table 5)",
                       description="Runs every scene N times (seeded, starts jittered) in the pybullet simulator "
                                   "with the shipped behaviour and each --pushing controller; reports per scene and "
                                   "controller the dribbling time, the reference walk time t_walk and % time "
                                   "increased (paper's and matched endpoints), % faults and the success rate, each "
                                   "with its 95%% confidence interval, and the first controller against the best "
                                   "of the others (Welch's t, Fisher's exact test). Markdown, CSV, summary.json, "
                                   "one PNG per scene. Finished runs are kept; call again with the same --out to "
                                   "resume.")
    p.add_argument("--scenes", default="1,2,3", help="comma-separated scene names or numbers (default 1,2,3)")
    p.add_argument("--runs", type=int, default=50, help="runs per scene (default 50)")
    p.add_argument("--profile", default="sim",
                   help="sim (nominal simulator), robot-like (calibration/sim/robot_like.yaml: the simulator "
                        "standing in for the physical NAO) or a calibration overlay FILE")
    p.add_argument("--scenes-file", type=Path, metavar="FILE", help="scenes YAML (default behaviour/scenes.yaml)")
    p.add_argument("--pushing", action="append", metavar="SPEC",
                   help="vx controller inside the pushing zone: policy[:FILE] | constant:VX | linear | flc "
                        "(repeatable or comma-separated; the first is the subject, the others its baselines; "
                        "default: the configured dribbling.pushing)")
    p.add_argument("--seed", type=int, default=1,
                   help="seed block: run i uses noise seed SEED*1000+i (default 1; block 0 was used while "
                        "developing aim_depth_mm, block 7 by tune-compensation)")
    p.add_argument("--no-jitter", action="store_true", help="start every run from the scene's exact start")
    p.add_argument("--out", type=Path, metavar="DIR", help="output folder (default runs/validate/<profile>)")
    p.add_argument("--record", action="store_true", help="write an MCAP log of every run to OUT/logs/")
    add_config_arguments(p)
    add_executor_arguments(p, os.cpu_count() or 1)
    add_json_argument(p)
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    from dribble.offline.pushing_choice import parse_pushing_list
    from dribble.offline.validation import ValidateSpec, resolve_profile, table_for_json, validate, write_outputs
    if args.runs < 1:
        raise DribbleError("--runs must be at least 1")
    if args.seed < 0:
        raise DribbleError("--seed must be >= 0")
    profile, overlays = resolve_profile(args.profile)
    out = args.out or Path("runs") / "validate" / profile
    spec = ValidateSpec(scenes=tuple(s.strip() for s in args.scenes.split(",") if s.strip()), runs=args.runs,
                        seed=args.seed, out=str(out), profile_overlays=overlays, robot=args.robot,
                        location=args.location, scenario=args.scenario, config=tuple(args.config),
                        scenes_file=str(args.scenes_file) if args.scenes_file else None, record=args.record,
                        jitter=not args.no_jitter)
    if args.pushing:
        spec = dataclasses.replace(spec, pushing=parse_pushing_list(args.pushing))
    else:
        from dribble.offline.pushing_choice import PushingChoice
        d = spec.load().settings.dribbling
        spec = dataclasses.replace(spec, pushing=(parse_pushing_list([d.pushing])[0] if d.pushing != "constant"
                                                  else PushingChoice("constant", vx_mm_s=d.constant_vx_mm_s),))
    try:
        with executor_from_args(args, progress=not args.json) as executor:
            summary = validate(spec, executor)
    except KeyboardInterrupt:
        print(f"dribble validate: interrupted; finished runs are kept in {out} (call again, with either "
              "executor, to resume)", file=sys.stderr)
        return 130
    command = result_command(sys.argv[1:])
    write_outputs(spec, summary, profile, command)
    if args.json:
        print_json({"profile": profile, "out": str(out), **table_for_json(summary)})
    else:
        print((Path(out) / "validation.md").read_text())
    return 0
