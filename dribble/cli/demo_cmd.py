"""`dribble demo`: the main job — scene 1 dribbled by the full stack in the pybullet simulator."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from dribble.cli.common import add_config_arguments, add_json_argument, load_from_args, print_json


def register(sub) -> None:
    p = sub.add_parser("demo", help="dribble a scene in the simulator with the shipped FLC and policy",
                       description="Runs a dribbling scene (default: scene 1) with the shipped tuned FLC and "
                                   "pushing policy, headless in the pybullet simulator, through the full stack "
                                   "(walking engine, loop, world model, behaviour). Measures t_walk in the same "
                                   "simulator, prints the indices and writes a run folder (config, seed, versions, "
                                   "MCAP log, trajectory plot).")
    p.add_argument("--scene", default="1", help="scene name or number from behaviour/scenes.yaml (default 1)")
    p.add_argument("--scenes-file", type=Path, metavar="FILE", help="scenes YAML (default behaviour/scenes.yaml)")
    p.add_argument("--seed", type=int, default=0, help="noise seed (default 0)")
    p.add_argument("--pushing", metavar="SPEC",
                   help="vx controller inside the pushing zone: policy[:FILE] | constant:VX | linear | flc "
                        "(default: the configured dribbling.pushing)")
    p.add_argument("--jitter", action="store_true",
                   help="start from the scene jittered by --seed (scenes.yaml `jitter`), as validation runs do")
    p.add_argument("--gui", action="store_true", help="show the pybullet GUI (needs a display)")
    p.add_argument("--video", type=Path, metavar="OUT.gif", help="also write a GIF of the run (software renderer)")
    p.add_argument("--out", type=Path, metavar="DIR", help="run folder (default runs/demo/<time>-<scene>)")
    p.add_argument("--no-record", action="store_true", help="do not write the MCAP log")
    add_config_arguments(p)
    add_json_argument(p)
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    from dribble.core.topics import EPISODE_TOPIC
    from dribble.offline.pushing_choice import parse_pushing
    from dribble.offline.run_folder import new_run_folder, write_provenance
    from dribble.offline.scenes.definitions import jittered, load_scenes
    from dribble.offline.scenes.reference_walk import time_to_x, walk_reference
    from dribble.offline.scenes.runner import (
        SceneRunner,
        episode_summary,
        make_recorder,
        plot_runs,
        record_runs,
        result_dict,
    )
    from dribble.offline.sim.session import simulation_settings
    from dribble.robot.loop.drivers import stop_on_signals

    loaded = load_from_args(args)
    base = loaded.settings
    if args.pushing:
        base = parse_pushing(args.pushing).apply(base)
    from dribble.robot.stack import build_push_controller
    build_push_controller(base)           # a missing policy file: clear error before anything starts
    settings = simulation_settings(base, seed=args.seed, gui=args.gui)
    scenes = load_scenes(args.scenes_file) if args.scenes_file else load_scenes()
    spec = scenes.scene(args.scene)       # unknown scene: clear error before anything starts
    name = scenes.scene_name(args.scene)
    if args.jitter:
        spec = jittered(spec, args.seed, scenes.jitter)
    video = None
    if args.video is not None:
        from sim_backend.video import GifRecorder
        video = GifRecorder(args.video)      # bad path or missing Pillow: clear error before the run
    folder = new_run_folder("demo", f"{name}-seed{args.seed}", args.out)
    write_provenance(folder, loaded, args.seed, {"scene": name, "scene_spec": spec.__dict__,
                                                "pushing": base.dribbling.pushing})
    w0 = time.perf_counter()
    walk = walk_reference(base, spec, scenes.reference_walk.lead_mm, args.seed)
    if walk.reason != "reached":
        from dribble.core.errors import DribbleError
        raise DribbleError(f"t_walk of {name}: the reference walk did not reach the goal line ({walk.reason})")
    t_walk = walk.t_walk_s
    recorder = None
    runner = None
    try:
        runner = SceneRunner(settings, scenes)
        if not args.no_record:
            recorder = make_recorder(folder / "log.mcap", settings, args.seed, name)
            record_runs(runner, recorder)
        if video is not None:
            backend = runner.session.backend
            runner.session.frame_hooks.append(lambda gt: video.on_frame(backend))
        with stop_on_signals(runner.session.stop):   # Ctrl-C / SIGTERM: end the run in a safe stand
            result = runner.run(name, args.seed, spec)
        if result.reason == "interrupted":
            print("dribble demo: interrupted; the run folder keeps what was recorded", file=sys.stderr)
        if recorder is not None:
            recorder.record(EPISODE_TOPIC, episode_summary(result, settings.field))
    finally:
        if runner is not None:
            runner.close()
        if recorder is not None:
            recorder.close()
    if video is not None:
        video.close()
    indices = result.indices(t_walk)
    t_walk_matched = time_to_x(walk.trace, result.robot_final_x_mm) if result.success else None
    indices["t_walk_matched_s"] = t_walk_matched
    indices["time_increased_matched_pct"] = (None if not t_walk_matched else
                                             100.0 * (result.time_s - t_walk_matched) / t_walk_matched)
    indices["pushing"] = base.dribbling.pushing
    plot_runs(folder / "trajectory.png", settings.field, [result],
              f"{name}: {'success' if result.success else result.reason}, t_f {result.time_s:.1f} s, "
              f"t_walk {t_walk:.1f} s")
    wall = time.perf_counter() - w0
    out = {**indices, "run_dir": str(folder), "wall_s": wall, "real_time_factor": (result.time_s + t_walk) / wall,
           "log": None if recorder is None else str(folder / "log.mcap"), "plot": str(folder / "trajectory.png"),
           "video": None if video is None else str(args.video), "motion_timing": result.motion_timing,
           "ball_profile": settings.ball.profile}
    (folder / "result.json").write_text(json.dumps({**out, "run": result_dict(result)}, indent=1))
    if args.json:
        print_json(out)
    else:
        print(f"{name} (seed {args.seed}): {'SUCCESS' if result.success else 'FAILED: ' + result.reason}")
        ball = settings.ball.selected
        print(f"  ball                 {settings.ball.profile} ({ball.diameter_mm:g} mm, {ball.mass_g:g} g)")
        print(f"  dribbling time t_f   {result.time_s:7.1f} s")
        print(f"  pushing controller   {base.dribbling.pushing}")
        print(f"  walk time t_walk     {t_walk:7.1f} s  (same behaviour, same path, no ball, max speed; until the "
              f"robot crosses the line)")
        print(f"  time increased       {indices['time_increased_pct']:7.1f} %  (paper's reading: t_f ends when the "
              f"ball crosses the line)")
        if t_walk_matched:
            print(f"  t_walk matched       {t_walk_matched:7.1f} s  (until the robot is as deep as the dribbling "
                  f"robot at t_f)")
            print(f"  time increased       {indices['time_increased_matched_pct']:7.1f} %  (matched endpoints)")
        print(f"  faults (rho > 500)   {result.faults_pct:7.1f} % of the time")
        t = result.motion_timing
        print(f"  wall time            {wall:7.1f} s")
        print(f"  motion frame compute p50 {t['p50_us']:.0f} us, p99 {t['p99_us']:.0f} us, max {t['max_us']:.0f} us, "
              f"{t['deadline_misses']} deadline misses")
        print(f"  run folder           {folder}")
    if result.reason == "interrupted":
        return 130
    return 0 if result.success else 1
