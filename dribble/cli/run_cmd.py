"""`dribble run`: the whole stack on one backend (a NAO over LoLA or CAN, the simulator, the in-memory robot)."""

from __future__ import annotations

import argparse
import dataclasses
import sys
import tempfile
import threading
from pathlib import Path

from dribble.cli.common import add_config_arguments, add_json_argument, load_from_args, print_json

_BACKENDS = ("lola", "pybullet", "memory", "can")


def register(sub) -> None:
    p = sub.add_parser("run", help="run the stack on a robot backend (lola, can) or the simulator/memory robot",
                       description="Runs motion and cognition on the chosen backend: realtime (two threads, paced "
                                   "by the robot) for lola and can, lockstep for pybullet and memory unless "
                                   "--clock says otherwise. Ctrl-C or SIGTERM end the run in a safe stand. Prints "
                                   "motion timing (p50/p99/max, deadline misses, late frames) and safety events.")
    p.add_argument("--backend", choices=_BACKENDS, required=True)
    p.add_argument("--clock", choices=("realtime", "lockstep"), help="default: realtime for lola/can, else lockstep")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--duration", type=float, metavar="S", help="stop after S seconds")
    g.add_argument("--frames", type=int, metavar="N", help="stop after N motion frames")
    p.add_argument("--cognition", choices=("dribbling", "look_around", "match"),
                   help="cognition.provider: the dribbling behaviour, stand and look around, or the dribbling "
                        "behaviour obeying the SPL GameController (match: the GameController client receives on "
                        "gamecontroller.bind_address:data_port; default: the configuration's)")
    p.add_argument("--percepts", choices=("backend", "socket", "none"),
                   help="cognition.percepts: ball/pose percepts from the backend (simulator), the percept socket "
                        "(backend.percept_socket), or none (default: the configuration's)")
    p.add_argument("--lola-socket", metavar="PATH", help="LoLA socket path (overrides backend.lola.socket_path)")
    p.add_argument("--bundle", type=Path, metavar="NAME.tar.gz", help="run the behaviour from a verified bundle")
    p.add_argument("--record", type=Path, metavar="LOG.mcap", help="record the run to an MCAP log")
    add_config_arguments(p)
    add_json_argument(p)
    p.set_defaults(handler=run)


def _settings_for(args: argparse.Namespace, loaded, bundle_dir: Path | None):
    from dribble.core.errors import DribbleError
    settings = loaded.settings
    clock = args.clock or ("realtime" if args.backend in ("lola", "can") else "lockstep")
    backend = dataclasses.replace(settings.backend, name=args.backend)
    if args.lola_socket:
        backend = dataclasses.replace(backend, lola=dataclasses.replace(backend.lola, socket_path=args.lola_socket))
    cognition = settings.cognition
    if args.cognition:
        cognition = dataclasses.replace(cognition, provider=args.cognition)
    if args.percepts:
        cognition = dataclasses.replace(cognition, percepts=args.percepts)
    settings = dataclasses.replace(settings, backend=backend, loop=dataclasses.replace(settings.loop, clock=clock),
                                   motion=dataclasses.replace(settings.motion, engine="walk"), cognition=cognition)
    if args.bundle is not None:
        if not args.bundle.is_file():
            raise DribbleError(f"--bundle {args.bundle}: file not found")
        try:
            from dribble.robot.bundle import verified_bundle
        except ImportError:
            raise DribbleError("--bundle: this installation has no bundle support (dribble.robot.bundle."
                               "verified_bundle is missing)") from None
        from dribble.cli.bundle_cmd import trusted_keys_from
        robot = args.backend in ("lola", "can")
        files = verified_bundle(args.bundle, bundle_dir, trusted_keys_from(args, loaded), require_trusted=robot,
                                why=f"the {args.backend} backend (a robot)")
        settings = dataclasses.replace(
            settings, dribbling=dataclasses.replace(settings.dribbling, policy=str(files.policy)),
            behaviour=dataclasses.replace(settings.behaviour, flc_parameters=str(files.flc)))
        if files.calibration is not None and args.backend == "pybullet":
            settings = dataclasses.replace(settings, backend=dataclasses.replace(
                settings.backend, pybullet=dataclasses.replace(settings.backend.pybullet,
                                                               calibration_file=str(files.calibration))))
    return settings


def run(args: argparse.Namespace) -> int:
    from dribble.core.errors import DribbleError
    if args.frames is not None and args.frames < 1:
        raise DribbleError(f"--frames must be at least 1, got {args.frames}")
    if args.duration is not None and not args.duration > 0:
        raise DribbleError(f"--duration must be positive, got {args.duration}")
    with tempfile.TemporaryDirectory(prefix="dribble-bundle-") as tmp:
        return _run(args, Path(tmp))


def _run(args: argparse.Namespace, bundle_dir: Path) -> int:
    from dribble.robot.loop.drivers import stop_on_signals
    from dribble.robot.stack import COGNITIONS, build_stack

    settings = _settings_for(args, load_from_args(args), bundle_dir)
    recorder = None
    if args.record is not None:
        from dribble.robot.recording.metadata import run_metadata
        from dribble.robot.recording.recorder import Recorder
        meta = run_metadata(settings, seed=0, robot=args.backend, cognition="dribble.robot.stack:build_cognition",
                            backend=args.backend, provider=COGNITIONS[settings.cognition.provider])
        recorder = Recorder(args.record, meta, block_when_full=settings.loop.clock == "lockstep")
    stack = None
    stop = threading.Event()
    try:
        stack = build_stack(settings, observers=() if recorder is None else (recorder,))
        loop = stack.loop
        with stop_on_signals(stop):
            print(f"dribble run: stack built ({args.backend} backend, {settings.loop.clock} clock, cognition "
                  f"{settings.cognition.provider}); SIGINT or SIGTERM stops it safely", file=sys.stderr, flush=True)
            if settings.loop.clock == "lockstep":
                loop.manage_backend = False
                loop.hal.open("lockstep")
                try:
                    result = loop.run_lockstep(frames=args.frames, duration_s=args.duration, stop=stop)
                finally:
                    loop.hal.close()
            else:
                result = loop.run_realtime(frames=args.frames, duration_s=args.duration, stop=stop)
    finally:
        if stack is not None:
            stack.close()
        if recorder is not None:
            recorder.close()
    out = {"backend": args.backend, "cognition": settings.cognition.provider, "bundle": None if args.bundle is None
           else str(args.bundle), "log": None if args.record is None else str(args.record), **result.as_dict()}
    stats = getattr(stack.backend, "stats", None)
    if callable(stats):
        out["backend_stats"] = stats()
    percept_stats = getattr(stack.percepts, "stats", None) if settings.cognition.percepts == "socket" else None
    if callable(percept_stats):
        out["percept_stats"] = percept_stats()
    if stack.gamecontroller is not None:
        out["gamecontroller_stats"] = stack.gamecontroller.stats()
    code = exit_code(result)
    out["exit_code"] = code
    if args.json:
        print_json(out)
    else:
        _print_summary(out)
    if code == EXIT_NO_FEEDBACK:
        print(f"dribble run: no sensor frame ever arrived from the {args.backend} backend (is the robot side "
              "running? see backend_stats)", file=sys.stderr)
    elif code == EXIT_UNSAFE_STOP:
        print(f"dribble run: the stop did not complete in loop.shutdown_timeout_ms (final posture: "
              f"{result.final_posture})", file=sys.stderr)
    return code


#: exit codes of `dribble run` (deploy/dribble.service treats 0 and 130 as a normal stop)
EXIT_OK, EXIT_NO_FEEDBACK, EXIT_UNSAFE_STOP, EXIT_SIGNAL = 0, 3, 4, 130


def exit_code(result) -> int:
    """What happened: no feedback ever (3), an incomplete stop (4), stopped by a signal (130), else 0."""
    if result.motion_frames == 0:
        return EXIT_NO_FEEDBACK
    if not result.final_safe:
        return EXIT_UNSAFE_STOP
    return EXIT_SIGNAL if result.stopped_by == "signal" else EXIT_OK


def _print_summary(out: dict) -> None:
    t = out["motion_timing"]
    print(f"dribble run ({out['backend']}, {out['clock']}, {out['cognition']}): {out['motion_frames']} motion "
          f"frames, {out['cognition_frames']} cognition frames in {out['wall_time_s']:.1f} s; stopped by "
          f"{out['stopped_by']}; final posture: {out['final_posture']}{'' if out['final_safe'] else ' (NOT SAFE)'}")
    print(f"  motion compute p50 {t['p50_us']:.0f} us, p99 {t['p99_us']:.0f} us, max {t['max_us']:.0f} us, "
          f"{t['deadline_misses']} deadline misses, {t['late_frames']} late frames "
          f"(period p50 {t['period_p50_us']:.0f} us, max {t['period_max_us']:.0f} us)")
    print(f"  safe-stand frames {out['safe_stand_frames']}, bad frames {out['bad_frames']}, "
          f"safety events {len(out['safety_events'])}")
    for ev in out["safety_events"][:20]:
        print(f"    {ev['source']}: {ev['reason']}")
    bs = out.get("backend_stats")
    if bs:
        print("  backend: " + ", ".join(f"{k} {v}" for k, v in bs.items() if not isinstance(v, list)))
    gs = out.get("gamecontroller_stats")
    if gs is not None:
        print("  GameController: " + ", ".join(f"{k} {v}" for k, v in gs.items()))
    sys.stdout.flush()
